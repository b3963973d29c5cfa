#include "apps/support/input_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "apps/support/config_limits.hpp"
#include "common/schema.hpp"
#include "config/schema_doc.hpp"
#include "drivers/log/raw_log.hpp"

namespace hesa {

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string config_identity(const HesaConfig& config) {
  auto copy = std::make_unique<HesaConfig>(config);
  schema::Section root;
  describe(root, *copy);
  *copy = config;  // describe() applies defaults to its targets
  const std::string text = config::to_yaml(root);
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::pair<std::string, std::string>> recording_metadata(const HesaConfig& config) {
  std::vector<std::pair<std::string, std::string>> m = {{"config_id", config_identity(config)}};
  if (has_engineering_override(config)) {
    m.emplace_back("engineering_override", config.engineering_override);
  }
  return m;
}

std::array<LogDeviceSummary, kDeviceCount> summarise_raw_log(const std::string& raw_path,
                                                             double max_seconds) {
  log::RawLogReader reader;
  reader.open(raw_path);
  reader.tolerate_torn_tail(true);  // a cut recording is the replay's to report (S32)
  std::array<LogDeviceSummary, kDeviceCount> out{};
  std::array<std::vector<double>, kDeviceCount> intervals;
  std::array<std::int64_t, kDeviceCount> last{};
  DeviceSample s;
  std::int64_t first = 0;
  bool any = false;
  while (reader.next(s)) {
    if (!any) first = s.stamp_ns;
    any = true;
    if (static_cast<double>(s.stamp_ns - first) * 1e-9 > max_seconds) break;
    const std::size_t d = index(s.device);
    if (out[d].rows > 0) intervals[d].push_back(static_cast<double>(s.stamp_ns - last[d]) * 1e-9);
    last[d] = s.stamp_ns;
    ++out[d].rows;
    if (!s.has_chip2) ++out[d].single_chip_rows;
  }
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    auto& v = intervals[d];
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    out[d].median_interval_s = v[v.size() / 2];
  }
  return out;
}

void check_log_fits_config(const HesaConfig& config, const std::string& config_path,
                           const std::string& raw_path, std::string* notes) {
  const auto summary = summarise_raw_log(raw_path);
  const double rate_hz = static_cast<double>(config.control.rate_hz);
  std::string problems;
  std::string missing;  ///< devices of the file without rows
  std::string log_shape;
  bool log_single_chip = true;
  bool log_dual_chip = true;
  double log_rate_min_hz = 0.0;
  bool have_rate = false;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const std::string name(kDeviceNames[d]);
    const LogDeviceSummary& s = summary[d];
    const ImuDeviceConfig& dev = config.devices.device[d];
    const double log_hz = s.median_interval_s > 0.0 ? 1.0 / s.median_interval_s : 0.0;
    if (s.rows > 0) {
      const bool single = s.single_chip_rows == s.rows;
      const bool dual = s.single_chip_rows == 0;
      log_single_chip = log_single_chip && single;
      log_dual_chip = log_dual_chip && dual;
      log_shape += (log_shape.empty() ? "" : ", ") + name + " " +
                   (single ? "1 chip"
                    : dual ? "2 chips"
                           : "1 and 2 chips mixed") +
                   (log_hz > 0.0 ? " at " + fixed(log_hz, 1) + " Hz" : "");
      if (log_hz > 0.0) {
        log_rate_min_hz = have_rate ? std::min(log_rate_min_hz, log_hz) : log_hz;
        have_rate = true;
      }
    }
    if (!dev.present) {
      if (s.rows > 0 && notes != nullptr) {
        *notes +=
            "device " + name + ": in the log, not in " + config_path + ": its rows are ignored\n";
      }
      continue;
    }
    if (s.rows == 0) {
      problems += "; device " + name + " of the device file has no rows in the log's first 10 s";
      missing += (missing.empty() ? "" : ", ") + name;
      continue;
    }
    if (dev.chips == 2 && s.single_chip_rows > 0) {
      problems += "; device " + name + ": the file says chips: 2, the log has " +
                  std::to_string(s.single_chip_rows) + " of " + std::to_string(s.rows) +
                  " rows without chip 2 (S23: a dual-chip device refuses a single-chip stream)";
    } else if (dev.chips == 1 && s.single_chip_rows < s.rows) {
      problems += "; device " + name + ": the file says chips: 1, the log has chip 2 on " +
                  std::to_string(s.rows - s.single_chip_rows) + " of " + std::to_string(s.rows) +
                  " rows (its cross-check would be off)";
    }
    if (log_hz > 0.0 && log_hz < 0.9 * rate_hz) {
      problems += "; device " + name + ": " + fixed(log_hz, 1) +
                  " samples/s in the log, below control.rate_hz " +
                  std::to_string(config.control.rate_hz) + " (most ticks would have no sample)";
    }
  }
  if (problems.empty()) return;
  std::string use;
  if (!missing.empty()) {
    use = "replay a log that has every device of the file, or use a device file without " + missing;
  } else if (log_single_chip && have_rate && std::abs(log_rate_min_hz - 100.0) < 10.0) {
    use =
        "use config/replay-tum-walk4.yaml (single-chip devices at 100 Hz, e.g. the real "
        "walking log tum_walk4)";
  } else if (log_dual_chip && have_rate && std::abs(log_rate_min_hz - 500.0) < 50.0) {
    use = "use config/hesa.yaml (dual-chip devices at 500 Hz)";
  } else {
    use = "use a device file whose devices, chips and control.rate_hz match the log";
  }
  throw std::runtime_error(raw_path + " does not fit the device file " + config_path + problems +
                           ". The log: " + (log_shape.empty() ? "no rows" : log_shape) + "; " +
                           use);
}

void check_recording_config(const HesaConfig& config, const std::string& config_path,
                            const log::Metadata& raw_metadata, const std::string& raw_path,
                            std::string* notes) {
  const std::string* recorded = raw_metadata.find("config_id");
  if (recorded == nullptr) {
    if (notes != nullptr) {
      *notes += raw_path +
                ": no config_id metadata (recorded before recordings carried one): cannot "
                "check that " +
                config_path + " is the device file it was recorded with\n";
    }
    return;
  }
  const std::string mine = config_identity(config);
  if (*recorded == mine) return;
  const std::string* recorded_path = raw_metadata.find("config");
  throw std::runtime_error(
      raw_path + " was recorded with another device file (config_id " + *recorded +
      (recorded_path != nullptr ? ", " + *recorded_path : std::string()) + "), not with " +
      config_path + " (config_id " + mine +
      "): its tick log reproduces the recorded run only with that file; replay with the device "
      "file it was recorded with, or without --ticks");
}

}  // namespace hesa

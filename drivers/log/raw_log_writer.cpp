#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/log/raw_log.hpp"
#include "drivers/log/raw_log_ranges.hpp"

namespace hesa::log {
namespace {

using detail::allowed_list;
using detail::kInt16Max;
using detail::kInt16Min;

void check_range_config(const std::optional<int>& v, const std::array<int, 4>& allowed,
                        const char* key) {
  if (v && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
    throw std::invalid_argument(std::string("raw-log writer: ") + key + " = " + std::to_string(*v) +
                                " is not one of " + allowed_list(allowed));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Writer

RawLogWriter::RawLogWriter(std::ostream& os, const RawLogWriterConfig& config)
    : out_(os), units_(config.units) {
  check_range_config(config.accel_range_g, kAccelRangesG, "accel_range_g");
  check_range_config(config.gyro_range_dps, kGyroRangesDps, "gyro_range_dps");
  if (units_ == SampleUnits::kRaw && (!config.accel_range_g || !config.gyro_range_dps)) {
    throw std::invalid_argument("raw-log writer: units raw needs accel_range_g and gyro_range_dps");
  }
  out_.text(kRawLogMagic);
  out_.end_line();
  out_.text(units_ == SampleUnits::kRaw ? "# units: raw" : "# units: si");
  out_.end_line();
  if (config.accel_range_g) {
    out_.text("# accel_range_g: ");
    out_.integer(*config.accel_range_g);
    out_.end_line();
  }
  if (config.gyro_range_dps) {
    out_.text("# gyro_range_dps: ");
    out_.integer(*config.gyro_range_dps);
    out_.end_line();
  }
  for (const auto& [key, val] : config.metadata) {
    const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-' || c == '.';
    });
    if (!key_ok || key == "units" || key == "accel_range_g" || key == "gyro_range_dps") {
      throw std::invalid_argument("raw-log writer: metadata key '" + key +
                                  "' is reserved or not [A-Za-z0-9_.-]+");
    }
    if (val.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("raw-log writer: metadata value of '" + key +
                                  "' contains a line end");
    }
    out_.text("# ");
    out_.text(key);
    out_.text(": ");
    out_.text(val);
    out_.end_line();
  }
  for (std::size_t i = 0; i < kRawLogColumnCount; ++i) {
    if (i > 0) out_.ch(',');
    out_.text(kRawLogColumns[i]);
  }
  out_.end_line();
}

bool RawLogWriter::cell_ok(double v) const noexcept {
  if (units_ == SampleUnits::kRaw) {
    return v >= static_cast<double>(kInt16Min) && v <= static_cast<double>(kInt16Max) &&
           v == std::floor(v);
  }
  return std::isfinite(v);
}

void RawLogWriter::check_chip(const ChipReading& c, int chip_no) const {
  const std::array<double, 7> v = {c.accel[0], c.accel[1], c.accel[2],   c.gyro[0],
                                   c.gyro[1],  c.gyro[2],  c.temperature};
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (cell_ok(v[i])) continue;
    if (i == 6 && units_ == SampleUnits::kSi && std::isnan(v[i])) continue;  // no temperature
    const std::size_t col = static_cast<std::size_t>(3 + 7 * (chip_no - 1)) + i;
    throw std::invalid_argument("raw-log writer: " + std::string(kRawLogColumns[col]) + " = " +
                                detail::format_double(v[i]) +
                                (units_ == SampleUnits::kRaw
                                     ? " is not an int16 register value (units raw)"
                                     : " is not finite (units si)"));
  }
}

void RawLogWriter::chip(const ChipReading& c) {
  const std::array<double, 7> v = {c.accel[0], c.accel[1], c.accel[2],   c.gyro[0],
                                   c.gyro[1],  c.gyro[2],  c.temperature};
  for (double x : v) {
    out_.ch(',');
    if (std::isnan(x)) continue;  // si temperature not reported: empty cell (checked before)
    if (units_ == SampleUnits::kRaw) {
      out_.integer(static_cast<std::int64_t>(x));
    } else {
      out_.number(x);
    }
  }
}

void RawLogWriter::write(const DeviceSample& s) {
  if (have_row_ && s.stamp_ns < last_t_ns_) {
    throw std::invalid_argument("raw-log writer: stamp_ns " + std::to_string(s.stamp_ns) +
                                " is before the previous row's " + std::to_string(last_t_ns_));
  }
  if (index(s.device) >= kDeviceCount) {
    throw std::invalid_argument("raw-log writer: unknown device id");
  }
  // Validate the whole row first, so a refused row leaves no partial text behind.
  check_chip(s.chip1, 1);
  if (s.has_chip2) check_chip(s.chip2, 2);
  out_.integer(s.stamp_ns);
  out_.ch(',');
  out_.text(device_name(s.device));
  out_.ch(',');
  out_.integer(s.seq);
  chip(s.chip1);
  if (s.has_chip2) {
    chip(s.chip2);
  } else {
    out_.text(",,,,,,,");
  }
  out_.end_line();
  last_t_ns_ = s.stamp_ns;
  have_row_ = true;
}

void RawLogWriter::flush() { out_.flush(); }

void write_raw_log(const std::string& path, const RawLogWriterConfig& config,
                   const std::vector<DeviceSample>& samples) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) throw std::runtime_error(path + ": cannot open for writing");
  RawLogWriter writer(os, config);
  for (const auto& s : samples) writer.write(s);
  try {
    writer.flush();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace hesa::log

// `hesa record --config FILE --output RAW.csv [--duration-s S]`: records raw-log v1
// (formats.md §1) from the configured real yIMUs until the duration ends or Ctrl-C. Rows are
// merged from the devices in t_ns order with a 250 ms reorder window.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli_checks.hpp"
#include "apps/command.hpp"
#include "apps/imu_devices.hpp"
#include "apps/support/output_files.hpp"
#include "drivers/log/raw_log.hpp"

namespace hesa::app {
namespace {

std::atomic<bool> g_record_stop{false};
void on_record_signal(int) { g_record_stop = true; }

struct RecordOptions {
  std::string config;
  std::string output;
  double duration_s = 0.0;  ///< 0: until interrupted
  bool force = false;
};

struct Later {
  bool operator()(const DeviceSample& a, const DeviceSample& b) const {
    return a.stamp_ns > b.stamp_ns;
  }
};

int run_record(const RecordOptions& o) {
  check_outputs({o.config}, {o.output}, o.force);
  const HesaConfig config = load_hesa_config(o.config);
  imu::DeviceManager manager;
  const ImuSetup setup = add_configured_devices(config, o.config, manager);
  for (DeviceId id : setup.simulated) {
    std::fprintf(stderr, "hesa record: devices.%s has source simulated: not recorded\n",
                 std::string(device_name(id)).c_str());
  }
  std::ofstream out(o.output, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot open " + o.output + " for writing");
  log::RawLogWriterConfig wc;
  wc.units = SampleUnits::kRaw;
  wc.accel_range_g = setup.accel_range_g;
  wc.gyro_range_dps = setup.gyro_range_dps;
  wc.metadata.emplace_back("recorded_by", "hesa record");
  wc.metadata.emplace_back("config", o.config);
  for (DeviceId id : setup.devices) {
    wc.metadata.emplace_back("source_" + std::string(device_name(id)), manager.describe(id));
  }
  log::RawLogWriter writer(out, wc);

  std::signal(SIGINT, on_record_signal);
  std::signal(SIGTERM, on_record_signal);
  manager.start();
  const std::int64_t start_ns = imu::monotonic_now_ns();
  const auto end_ns = start_ns + static_cast<std::int64_t>(o.duration_s * 1e9);
  constexpr std::int64_t kReorderNs = 250'000'000;
  std::priority_queue<DeviceSample, std::vector<DeviceSample>, Later> pending;
  std::int64_t last_written_ns = 0;
  std::uint64_t written = 0;
  std::uint64_t late = 0;
  const auto write_until = [&](std::int64_t limit_ns) {
    while (!pending.empty() && pending.top().stamp_ns <= limit_ns) {
      const DeviceSample s = pending.top();
      pending.pop();
      if (s.stamp_ns < last_written_ns) {
        ++late;  // arrived after its place in the file was written
        continue;
      }
      writer.write(s);
      last_written_ns = s.stamp_ns;
      ++written;
    }
  };
  std::fprintf(stderr, "hesa record: recording %zu device(s) to %s%s\n", setup.devices.size(),
               o.output.c_str(), o.duration_s > 0 ? "" : " until Ctrl-C");
  while (!g_record_stop.load()) {
    const std::int64_t now = imu::monotonic_now_ns();
    if (o.duration_s > 0 && now >= end_ns) break;
    DeviceSample s;
    for (DeviceId id : setup.devices) {
      while (manager.pop(id, s)) pending.push(s);
    }
    write_until(now - kReorderNs);
    const timespec ts{0, 1'000'000};
    ::nanosleep(&ts, nullptr);
  }
  manager.stop();
  DeviceSample s;
  for (DeviceId id : setup.devices) {
    while (manager.pop(id, s)) pending.push(s);
  }
  write_until(INT64_MAX);
  writer.flush();
  out.close();
  if (!out) throw std::runtime_error("writing " + o.output + " failed");

  int rc = kExitOk;
  const std::int64_t now = imu::monotonic_now_ns();
  std::fprintf(stderr, "hesa record: %llu rows written to %s",
               static_cast<unsigned long long>(written), o.output.c_str());
  if (late > 0)
    std::fprintf(stderr, " (%llu late samples dropped)", static_cast<unsigned long long>(late));
  std::fprintf(stderr, "\n");
  for (DeviceId id : setup.devices) {
    const imu::DeviceHealth h = manager.health(id, now);
    std::fprintf(stderr,
                 "  %-11s %s: %llu samples, %llu lost, %llu CRC errors, %llu cut-short frames, "
                 "%llu duplicates, %llu disconnects\n",
                 std::string(device_name(id)).c_str(), manager.describe(id).c_str(),
                 static_cast<unsigned long long>(h.samples),
                 static_cast<unsigned long long>(h.lost),
                 static_cast<unsigned long long>(h.crc_errors),
                 static_cast<unsigned long long>(h.truncated_frames),
                 static_cast<unsigned long long>(h.duplicates),
                 static_cast<unsigned long long>(h.disconnects));
    if (h.samples == 0) {
      const std::string why = manager.last_error(id);
      std::fprintf(stderr, "  %s delivered no sample%s%s\n", std::string(device_name(id)).c_str(),
                   why.empty() ? "" : ": ", why.c_str());
      rc = kExitFailure;
    }
  }
  return rc;
}

void register_record(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = root.add_subcommand(
      "record", "record raw-log v1 from the configured real yIMUs (serial or i2c)");
  cmd->add_option("--config", o->config, "the YAML device file")->required();
  cmd->add_option("--output", o->output, "the raw-log v1 file to write")->required();
  cmd->add_flag("--force", o->force, "replace an existing output file");
  cmd->add_option("--duration-s", o->duration_s, "stop after this many seconds (0: at Ctrl-C)")
      ->check(finite_range(0.0, kMaxDurationS));
  commands.push_back({cmd, [o] { return run_record(*o); }});
}

}  // namespace

HESA_REGISTER_COMMAND("record", register_record);

}  // namespace hesa::app

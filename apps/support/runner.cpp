#include "apps/support/runner.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <thread>
#include <vector>

#include "apps/imu_devices.hpp"
#include "apps/support/setup.hpp"
#include "apps/support/sim_plant.hpp"
#include "common/units.hpp"
#include "controller/cycle.hpp"
#include "controller/runtime/realtime.hpp"
#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/imu/device_manager.hpp"
#include "drivers/log/event_log.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/raw_reorder.hpp"
#include "drivers/log/replay_out.hpp"
#include "drivers/log/tick_log.hpp"

namespace hesa {

struct ControlLoop::Parts {
  std::unique_ptr<controller::Cycle> cycle;
  // Simulated hardware.
  std::unique_ptr<SimPlant> plant;
  // Real hardware.
  std::unique_ptr<imu::DeviceManager> devices;
  std::unique_ptr<can::SocketCanBus> socket_bus;
  std::unique_ptr<can::ActuatorBus> real_actuators;
  std::array<std::unique_ptr<can::AkMitActuator>, kSideCount> real_drives;
  can::ActuatorBus* actuators = nullptr;
  std::array<bool, kDeviceCount> present{};
  double dt_s = 0.002;
};

ControlLoop::ControlLoop(const HesaConfig& config, const RunOptions& options)
    : parts_(std::make_unique<Parts>()),
      queue_(std::make_unique<SnapshotQueue>()),
      scratch_(std::make_unique<RunSnapshot>()),
      emergency_stop_(options.emergency_stop),
      reset_(options.reset),
      assist_operator_(config.control.rate_hz) {
  const std::string& file = options.config_path;
  Parts& p = *parts_;
  std::string notes;
  const controller::CycleConfig cc =
      make_cycle_config(config, SampleUnits::kRaw, std::nullopt, &notes);
  p.cycle = std::make_unique<controller::Cycle>(cc);
  if (const std::string problem = p.cycle->config_problem(); !problem.empty()) {
    throw std::runtime_error(file + ": the controller refuses this config: " + problem);
  }
  p.dt_s = cc.period_s;

  // Devices: all simulated or all real.
  int simulated = 0, real = 0;
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    const ImuDeviceConfig& d = config.devices.device[i];
    p.present[i] = d.present;
    if (!d.present) continue;
    (d.source() == ImuSource::kSimulated ? simulated : real) += 1;
  }
  if (simulated > 0 && real > 0) {
    throw std::runtime_error(file +
                             ": devices: mixes `source: simulated` and real devices; "
                             "hesa run takes either the simulated wearer or real yIMUs");
  }
  int sim_drives = 0, real_drives = 0;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const ActuatorConfig& a = config.actuators.hip[s];
    if (!config.actuators_present || !a.present) continue;
    (a.protocol() == ActuatorProtocol::kSimulated ? sim_drives : real_drives) += 1;
  }
  simulated_devices_ = real == 0;
  const ImuDeviceConfig& torso = config.devices[DeviceId::kTorso];
  accel_range_g_ = static_cast<int>(torso.accel_range_g);
  gyro_range_dps_ = static_cast<int>(torso.gyro_range_dps);

  if (simulated_devices_) {
    if (real_drives > 0) {
      throw std::runtime_error(
          file +
          ": actuators: real drives with simulated devices: the simulated wearer is "
          "moved by the emulated drives; set every actuators.<side>.protocol: simulated, "
          "or configure real devices");
    }
    p.plant =
        std::make_unique<SimPlant>(config, sim::resolve_scenario(options.scenario), options.seed);
    p.actuators = &p.plant->actuators();
    description_ = "simulated wearer (scenario " + options.scenario + ", seed " +
                   std::to_string(options.seed) + ") and " + std::to_string(sim_drives) +
                   " emulated AK drive(s) on an in-process CAN bus";
    return;
  }

  // Real yIMUs: check every device node exists before any thread starts.
  p.devices = std::make_unique<imu::DeviceManager>();
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    const auto id = static_cast<DeviceId>(i);
    const ImuDeviceConfig& d = config.devices[id];
    if (!d.present) continue;
    const std::string key = "devices." + std::string(device_name(id));
    const bool serial = d.source() == ImuSource::kSerial;
    const std::string& node = serial ? d.serial_port : d.i2c_bus;
    if (::access(node.c_str(), R_OK | W_OK) != 0) {
      throw std::runtime_error(file + ": " + key + (serial ? ".serial_port" : ".i2c_bus") + ": " +
                               node + ": " + std::strerror(errno) + ": connect the " +
                               std::string(device_name(id)) + " yIMU (or fix the path), or set " +
                               key + ".source: simulated");
    }
  }
  // Adds them (apps/imu_devices.hpp, as `hesa record`): one range pair for all devices.
  const app::ImuSetup setup = app::add_configured_devices(config, file, *p.devices);
  accel_range_g_ = setup.accel_range_g;
  gyro_range_dps_ = setup.gyro_range_dps;
  for (DeviceId id : setup.devices) {
    description_ += (description_.empty() ? "" : ", ") + p.devices->describe(id);
  }
  if (sim_drives > 0) {
    throw std::runtime_error(file +
                             ": actuators: `protocol: simulated` drives with real devices "
                             "cannot move the wearer; set actuators.<side>.protocol: ak_mit, or "
                             "remove the actuators section to run without drives");
  }
  if (real_drives > 0) {
    can::SocketCanOptions so;
    so.interface = config.actuators.can_interface;
    try {
      p.socket_bus = std::make_unique<can::SocketCanBus>(so);
    } catch (const std::exception& e) {
      throw std::runtime_error(file + ": actuators.can_interface: " + e.what() +
                               "; bring the interface up (`ip link set " + so.interface +
                               " up type can bitrate 1000000`) or set actuators.<side>.protocol: "
                               "simulated with simulated devices");
    }
    p.real_actuators = std::make_unique<can::ActuatorBus>(*p.socket_bus);
    const can::AkModelTable models;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const ActuatorConfig& a = config.actuators.hip[s];
      if (!a.present) continue;
      if (a.protocol() != ActuatorProtocol::kAkMit) {
        throw std::runtime_error(file + ": actuators." +
                                 std::string(side_name(static_cast<Side>(s))) +
                                 "_hip.protocol: cia402 is not wired into hesa run yet; use "
                                 "`hesa actuators check` for CiA 402 drives");
      }
      can::AkMitDriveConfig drive;
      drive.motor_id = a.can_node_id;
      drive.model = a.model_index;
      can::TransmissionConfig t;
      t.gear_ratio = a.gear_ratio;
      t.inverted = a.direction < 0;
      t.zero_offset_rad =
          static_cast<double>(a.direction) * a.zero_offset_deg * kRadPerDeg / a.gear_ratio;
      can::ActuatorLimits limits;
      limits.torque_max_nm = config.safety.torque_max_nm;
      limits.feedback_timeout_s = config.safety.stream_timeout_s;
      p.real_drives[s] = std::make_unique<can::AkMitActuator>(
          *p.socket_bus, drive, models.models[a.model_index], t, limits);
      p.real_actuators->attach(static_cast<Side>(s), p.real_drives[s].get());
    }
    p.actuators = p.real_actuators.get();
    description_ += ", AK drives on " + so.interface;
  }
}

ControlLoop::~ControlLoop() {
  if (parts_ && parts_->devices) parts_->devices->stop();
}

void ControlLoop::start_devices() {
  if (parts_->devices) parts_->devices->start();
}

double ControlLoop::period_s() const noexcept { return parts_->dt_s; }

const TickOutput& ControlLoop::last_output() const noexcept { return scratch_->out; }

bool ControlLoop::device_present(DeviceId device) const noexcept {
  return parts_->present[index(device)];
}

bool ControlLoop::reader_health(DeviceId device, std::int64_t now_ns,
                                imu::DeviceHealth& out) const noexcept {
  if (!parts_->devices || !parts_->devices->has(device)) return false;
  out = parts_->devices->health(device, now_ns);
  return true;
}

// rt-safe
void ControlLoop::tick(std::int64_t now_ns, bool previous_overran, bool release,
                       const dds::LoopStatsValues& loop) noexcept {
  Parts& p = *parts_;
  RunSnapshot& snap = *scratch_;
  TickInput& in = snap.in;
  for (auto& b : in.devices) {
    b.count = 0;
    b.dropped = 0;
  }
  std::int64_t stamp_ns = now_ns;
  if (p.plant) {
    // One wearer step per tick, also after missed periods: a tick's batch then holds one
    // sample per device, which raw-log v1 (time order) and the tick log's per-device batches
    // agree on, so the recording replays exactly. Missed periods slow the simulated clock.
    stamp_ns = p.plant->stamp_ns();
    const sim::TickSamples& samples = p.plant->step(sim::HardwareFaults{}, p.dt_s);
    for (std::size_t i = 0; i < samples.count; ++i) {
      const DeviceSample& sample = samples.samples[i];
      if (!p.present[index(sample.device)]) continue;
      DeviceBatch& b = in.devices[index(sample.device)];
      if (b.count < kMaxSamplesPerTick) {
        b.samples[b.count++] = sample;
      } else {
        ++b.dropped;
      }
    }
  } else {
    for (std::size_t i = 0; i < kDeviceCount; ++i) {
      if (!p.present[i]) continue;
      DeviceBatch& b = in.devices[i];
      DeviceSample sample;
      while (p.devices->pop(static_cast<DeviceId>(i), sample)) {
        if (b.count < kMaxSamplesPerTick) {
          b.samples[b.count++] = sample;
        } else {
          ++b.dropped;
        }
      }
    }
    if (p.actuators) p.actuators->poll(stamp_ns);
  }
  in.stamp_ns = stamp_ns;
  if (p.actuators) {
    p.actuators->feedback(in.actuators, stamp_ns);
    in.bus = p.actuators->state();
  } else {
    in.actuators = {};
    in.bus = BusState::kActive;
  }
  in.op = OperatorCommand{};
  in.op.link_alive = true;
  in.op.assist = assist_operator_.step(last_mode_) && !release;
  in.op.emergency_stop = emergency_stop_ && emergency_stop_->load(std::memory_order_relaxed);
  // The signal handler toggles the flag; the control thread treats a change as the edge.
  if (reset_) {
    const bool r = reset_->load(std::memory_order_relaxed);
    in.op.reset = r != last_reset_;
    last_reset_ = r;
  }
  in.previous_tick_overran = previous_overran;

  p.cycle->step(in, snap.out);
  const TickOutput& out = snap.out;
  const auto& monitors = p.cycle->supervisor().state().devices;
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    samples_[i] += in.devices[i].count;
    DeviceTickHealth& h = snap.health[i];
    h.samples = samples_[i];
    h.lost = monitors[i].lost_samples_total;
    h.last_sample_ns = monitors[i].last_valid_stamp_ns;
    h.seen = monitors[i].seen;
  }

  if (p.actuators) {
    if (out.drives_enabled && !drives_on_) p.actuators->enable_all(stamp_ns);
    if (!out.drives_enabled && drives_on_) p.actuators->disable_all(stamp_ns);
    drives_on_ = out.drives_enabled;
    std::array<double, kSideCount> command{};
    for (std::size_t s = 0; s < kSideCount; ++s) command[s] = out.legs[s].torque_command_nm;
    p.actuators->command(command, stamp_ns);
  }
  last_frame_ns_ = runtime::monotonic_ns();
  last_mode_ = out.mode;
  ++ticks_;
  snap.loop = loop;
  snap.loop.telemetry_dropped = dropped_.load(std::memory_order_relaxed);
  if (!queue_->try_push(snap)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

// rt-safe
void ControlLoop::disable_drives(std::int64_t now_ns) noexcept {
  if (!parts_->actuators) return;
  parts_->actuators->command({}, now_ns);
  parts_->actuators->disable_all(now_ns);
  drives_on_ = false;
}

// ---- The threads ------------------------------------------------------------------------------

namespace {

std::ofstream open_out(const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return f;
}

void block_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  sigaddset(&set, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

/// Telemetry thread: turns the latest snapshot into rt/hesa/health samples, the rate from the
/// samples counted since the previous health sample over the snapshots' own clock.
class HealthReporter {
 public:
  HealthReporter(const ControlLoop& loop, double stream_timeout_s)
      : loop_(loop), timeout_ns_(static_cast<std::int64_t>(stream_timeout_s * 1e9)) {}

  template <typename Publish>
  void report(const RunSnapshot& s, Publish&& publish) {
    for (std::size_t i = 0; i < kDeviceCount; ++i) {
      const auto id = static_cast<DeviceId>(i);
      if (!loop_.device_present(id)) continue;
      const DeviceTickHealth& t = s.health[i];
      dds::DeviceHealthValues h;
      h.device = id;
      h.tick = s.out.tick;
      h.stamp_ns = s.in.stamp_ns;
      h.samples = t.samples;
      h.lost = t.lost;
      if (previous_[i].valid && s.in.stamp_ns > previous_[i].stamp_ns) {
        h.rate_hz = static_cast<double>(t.samples - previous_[i].samples) * 1e9 /
                    static_cast<double>(s.in.stamp_ns - previous_[i].stamp_ns);
      }
      previous_[i] = {true, t.samples, s.in.stamp_ns};
      if (t.seen) {
        const std::int64_t age_ns = s.in.stamp_ns - t.last_sample_ns;
        h.last_sample_age_ms = static_cast<double>(age_ns) / 1e6;
        h.stale = age_ns > timeout_ns_;
      } else {
        h.last_sample_age_ms = -1.0;
        h.stale = true;
      }
      imu::DeviceHealth r;
      if (loop_.reader_health(id, imu::monotonic_now_ns(), r)) {
        h.connected = r.connected;
        h.dropped = r.queue_drops;
        h.crc_errors = r.crc_errors;
      }
      publish(h);
    }
  }

 private:
  struct Previous {
    bool valid = false;
    std::uint64_t samples = 0;
    std::int64_t stamp_ns = 0;
  };
  const ControlLoop& loop_;
  std::int64_t timeout_ns_;
  std::array<Previous, kDeviceCount> previous_{};
};

struct Recording {
  std::ofstream raw_file, tick_file, out_file, event_file;
  std::unique_ptr<log::RawLogWriter> raw;
  std::unique_ptr<log::TickLogWriter> ticks;
  std::unique_ptr<log::ReplayOutWriter> out;
  std::unique_ptr<log::EventLogWriter> events;
  std::uint64_t rows = 0;
  std::string notes;

  void flush() {
    if (raw) raw->flush();
    if (ticks) ticks->flush();
    if (out) out->flush();
    if (events) events->flush();
  }
  /// raw-log v1 order (drivers/log/raw_reorder.hpp): a sample that arrives behind rows already
  /// written (overload) is left out and counted, and the tick log ends there (the replay of the
  /// ticks needs every sample).
  log::RawReorderBuffer reorder;

  void write_raw(std::uint64_t tick, bool all) {
    const auto write = [this](const DeviceSample& p) { raw->write(p); };
    const auto late = [this, tick](const DeviceSample& p, std::int64_t lateness_ns) {
      if (reorder.late_samples() == 1 && ticks) {
        notes += std::string("tick log ends at tick ") + std::to_string(tick) + ": a " +
                 std::string(device_name(p.device)) + " sample arrived " +
                 std::to_string(static_cast<double>(lateness_ns) * 1e-6) +
                 " ms behind rows already in the raw log (the raw log goes on; `hesa replay "
                 "--ticks` is exact up to here)\n";
        ticks->flush();
        ticks.reset();
      }
    };
    if (all) {
      reorder.release_all(write, late);
    } else {
      reorder.release(write, late);
    }
  }
  void raw_failed(std::uint64_t tick, const std::invalid_argument& e) {
    notes += std::string("raw log and tick log end at tick ") + std::to_string(tick) + ": " +
             e.what() + "\n";
    raw->flush();
    raw.reset();
    if (ticks) {
      ticks->flush();
      ticks.reset();
    }
  }
  /// End of the run: the samples still held.
  void finish(std::uint64_t tick) {
    if (!raw) return;
    try {
      write_raw(tick, true);
    } catch (const std::invalid_argument& e) {
      raw_failed(tick, e);
    }
    if (reorder.late_samples() > 0) {
      notes += std::string("raw log: ") + std::to_string(reorder.late_samples()) +
               " samples left out, each arrived behind rows already written (up to " +
               std::to_string(static_cast<double>(reorder.late_max_ns()) * 1e-6) +
               " ms late: the machine was overloaded); the reorder hold was raised to " +
               std::to_string(static_cast<double>(reorder.hold_ns()) * 1e-6) + " ms\n";
    }
  }
  void write(const RunSnapshot& s) {
    if (raw) {
      try {
        for (std::size_t d = 0; d < kDeviceCount; ++d) {
          const DeviceBatch& b = s.in.devices[d];
          reorder.add_tick(std::span<const DeviceSample>(b.samples.data(), b.count),
                           s.in.stamp_ns);
        }
        write_raw(s.out.tick, false);
      } catch (const std::invalid_argument& e) {
        raw_failed(s.out.tick, e);
      }
    }
    if (ticks) ticks->write(log::make_tick_record(s.in));
    if (out) {
      try {
        out->write(s.out);
      } catch (const std::invalid_argument& e) {
        notes += std::string("replay-out row skipped: ") + e.what() + "\n";
      }
    }
    if (events) events->write(s.out);
    ++rows;
  }
};

}  // namespace

RunReport run_realtime(const HesaConfig& config, const RunOptions& options) {
  RunReport report;
  ControlLoop loop(config, options);

  // Telemetry publisher (used by the telemetry thread only).
  std::unique_ptr<dds::TelemetryPublisher> publisher;
  if (config.telemetry.enabled) {
    dds::ParticipantConfig pc;
    pc.domain_id = static_cast<std::uint32_t>(options.domain_id >= 0 ? options.domain_id
                                                                     : config.telemetry.domain_id);
    pc.transport = config.telemetry.transport() == TelemetryTransport::kNetwork
                       ? dds::Transport::kNetwork
                       : dds::Transport::kShmAndLoopback;
    pc.name = "hesa_run";
    dds::StateQos sq;
    sq.reliable = config.telemetry.state_reliable();
    sq.max_blocking_s = config.telemetry.state_max_blocking_s;
    publisher = std::make_unique<dds::TelemetryPublisher>(pc, sq);
    if (!options.quiet) {
      std::fprintf(
          stderr, "hesa run: telemetry on DDS domain %u (%s), topics %s (%s), %s, %s (%.1f Hz)\n",
          pc.domain_id, kTelemetryTransportNames[config.telemetry.transport_index],
          dds::kStateTopic, kStateReliabilityNames[config.telemetry.state_reliability_index],
          dds::kEventTopic, dds::kHealthTopic, config.telemetry.health_rate_hz);
    }
  }

  // Recording.
  Recording rec;
  std::string dir = options.record_dir;
  if (dir.empty() && config.recording.enabled) {
    dir = config.recording.directory + "/run-" + std::to_string(::time(nullptr));
  }
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
      throw std::runtime_error("cannot create the recording directory " + dir + ": " +
                               ec.message());
    rec.raw_file = open_out(dir + "/raw.csv");
    log::RawLogWriterConfig rc;
    rc.units = SampleUnits::kRaw;
    rc.accel_range_g = loop.accel_range_g();
    rc.gyro_range_dps = loop.gyro_range_dps();
    rc.metadata = {{"source", "hesa run: " + loop.description()}, {"config", options.config_path}};
    rec.raw = std::make_unique<log::RawLogWriter>(rec.raw_file, rc);
    rec.tick_file = open_out(dir + "/ticks.csv");
    rec.ticks = std::make_unique<log::TickLogWriter>(rec.tick_file);
    rec.out_file = open_out(dir + "/replay_out.csv");
    rec.out = std::make_unique<log::ReplayOutWriter>(rec.out_file);
    rec.event_file = open_out(dir + "/events.csv");
    rec.events = std::make_unique<log::EventLogWriter>(rec.event_file);
    report.recording_dir = dir;
  }
  if (!options.quiet) std::fprintf(stderr, "hesa run: %s\n", loop.description().c_str());

  std::atomic<bool> control_done{false};
  std::atomic<bool> started{false};
  std::string telemetry_error;

  std::thread telemetry([&] {
    block_signals();
    pthread_setname_np(pthread_self(), "hesa-telemetry");
    RunSnapshot s;
    std::int64_t last_flush = runtime::monotonic_ns();
    const std::int64_t every = std::max<std::int64_t>(1, options.publish_every);
    HealthReporter health(loop, config.safety.stream_timeout_s);
    const auto health_every_ns =
        static_cast<std::int64_t>(1e9 / std::max(0.1, config.telemetry.health_rate_hz));
    std::int64_t last_health = 0;
    bool have_snapshot = false;
    try {
      for (;;) {
        if (!loop.queue().try_pop(s)) {
          if (control_done.load(std::memory_order_acquire) && loop.queue().size() == 0) break;
          std::this_thread::sleep_for(std::chrono::microseconds(500));
        } else {
          if (publisher) {
            if (static_cast<std::int64_t>(s.out.tick % static_cast<std::uint64_t>(every)) == 0) {
              (publisher->publish(s.out, s.loop) ? report.published : report.publish_failed) += 1;
            }
            for (std::uint8_t e = 0; e < s.out.event_count; ++e) {
              publisher->publish(s.out.events[e]);
              ++report.events;
            }
          } else {
            report.events += s.out.event_count;
          }
          rec.write(s);
          have_snapshot = true;
        }
        const std::int64_t now = runtime::monotonic_ns();
        if (publisher && have_snapshot && now - last_health >= health_every_ns) {
          health.report(s, [&](const dds::DeviceHealthValues& h) {
            if (publisher->publish(h)) ++report.health_published;
          });
          last_health = now;
        }
        if (now - last_flush >= 500'000'000) {  // S32: at least once a second
          rec.flush();
          last_flush = now;
        }
      }
    } catch (const std::exception& e) {
      telemetry_error = e.what();
    }
    rec.finish(s.out.tick);
    rec.flush();
  });

  std::thread control([&] {
    block_signals();
    pthread_setname_np(pthread_self(), "hesa-control");
    runtime::RealtimeConfig rt;
    rt.fifo = options.realtime;
    rt.lock_memory = options.realtime;
    rt.cpu = options.cpu;
    const runtime::RealtimeReport granted = runtime::apply_realtime(rt);
    report.realtime_notes = std::string("SCHED_FIFO ") +
                            (granted.fifo ? "granted" : "not granted") + ", mlockall " +
                            (granted.memory_locked ? "granted" : "not granted") + ", affinity " +
                            (options.cpu < 0    ? "not requested"
                             : granted.affinity ? "granted"
                                                : "refused") +
                            (granted.notes.empty() ? "" : " (" + granted.notes + ")");
    started = true;
    loop.start_devices();
    const auto period_ns = static_cast<std::int64_t>(std::llround(loop.period_s() * 1e9));
    runtime::PeriodicClock clock(period_ns);
    auto wake = std::make_unique<runtime::LatencyHistogram>();
    auto step = std::make_unique<runtime::LatencyHistogram>();
    auto frame = std::make_unique<runtime::LatencyHistogram>();
    const std::int64_t start_ns = runtime::monotonic_ns() + period_ns;
    clock.start(start_ns);
    const std::int64_t end_ns = options.duration_s > 0
                                    ? start_ns + static_cast<std::int64_t>(options.duration_s * 1e9)
                                    : INT64_MAX;
    dds::LoopStatsValues stats;
    bool releasing = false;
    std::int64_t release_deadline_ns = 0;
    const double wind_down_s = config.cycle.assist.ramp_out_s + 1.0;
    std::int64_t previous_late = 0, previous_step = 0;
    std::uint64_t sleeps = 0;
    rusage usage_start{};
    getrusage(RUSAGE_THREAD, &usage_start);  // before the loop: the loop itself makes no call
    for (;;) {
      const std::int64_t end_late = runtime::monotonic_ns() - clock.deadline_ns();
      const bool overran = end_late > 0;
      std::int64_t missed = 0;
      const std::int64_t late = clock.wait(missed);
      ++sleeps;
      const std::int64_t woke = runtime::monotonic_ns();
      wake->add(late);
      report.missed_periods += static_cast<std::uint64_t>(missed);
      if (overran) {
        ++report.overruns;
        if (report.overrun_record_count < kOverrunRecords) {
          OverrunRecord& r = report.overrun_records[report.overrun_record_count++];
          r.tick = loop.ticks();  // the index of the tick about to run
          r.previous_wake_late_us = static_cast<double>(previous_late) / 1e3;
          r.previous_step_us = static_cast<double>(previous_step) / 1e3;
          r.previous_end_late_us = static_cast<double>(end_late) / 1e3;
        }
      }
      previous_late = late;
      const bool stop_now =
          (options.stop && options.stop->load(std::memory_order_relaxed)) || woke >= end_ns;
      if (stop_now && !releasing) {
        releasing = true;
        release_deadline_ns = woke + static_cast<std::int64_t>(wind_down_s * 1e9);
      }
      loop.tick(woke, overran, releasing, stats);
      const std::int64_t done = runtime::monotonic_ns();
      previous_step = done - woke;
      step->add(done - woke);
      if (report.deadline_overrun_tick == 0 &&
          loop.last_output().faults.test(Fault::kDeadlineOverrun)) {
        report.deadline_overrun_tick = loop.last_output().tick;
      }
      frame->add(loop.last_frame_ns() - woke);
      stats.overruns = report.overruns;
      stats.step_time_max_us = step->max_us();
      stats.wake_latency_max_us = wake->max_us();
      if ((loop.ticks() & 511u) == 0) stats.wake_latency_median_us = wake->percentile_us(0.5);
      if (releasing) {
        const TickOutput& out = loop.last_output();
        const bool wound_down = out.mode != Mode::kAssist && out.legs[0].torque_command_nm == 0.0 &&
                                out.legs[1].torque_command_nm == 0.0;
        if (wound_down || woke >= release_deadline_ns) {
          loop.disable_drives(woke);
          break;
        }
      }
    }
    rusage usage_end{};
    getrusage(RUSAGE_THREAD, &usage_end);
    report.control_sleeps = sleeps;
    report.control_voluntary_switches =
        static_cast<std::uint64_t>(usage_end.ru_nvcsw - usage_start.ru_nvcsw);
    report.control_involuntary_switches =
        static_cast<std::uint64_t>(usage_end.ru_nivcsw - usage_start.ru_nivcsw);
    report.ticks = loop.ticks();
    report.wake_median_us = wake->percentile_us(0.5);
    report.wake_p99_us = wake->percentile_us(0.99);
    report.wake_p999_us = wake->percentile_us(0.999);
    report.wake_max_us = wake->max_us();
    report.step_median_us = step->percentile_us(0.5);
    report.step_p99_us = step->percentile_us(0.99);
    report.step_max_us = step->max_us();
    report.frame_median_us = frame->percentile_us(0.5);
    report.frame_p99_us = frame->percentile_us(0.99);
    report.frame_p999_us = frame->percentile_us(0.999);
    report.frame_max_us = frame->max_us();
    report.final_mode = loop.last_output().mode;
    report.last_tick = loop.last_output().tick;
    report.drives_enabled_at_exit = false;
    control_done.store(true, std::memory_order_release);
  });
  // Say at start what real-time scheduling was granted (bounded wait for the control thread).
  for (int i = 0; i < 2000 && !started; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!options.quiet)
    std::fprintf(stderr, "hesa run: control thread: %s\n", report.realtime_notes.c_str());
  control.join();
  telemetry.join();
  report.telemetry_dropped = loop.dropped();
  report.recorded_ticks = rec.rows;
  report.notes = rec.notes;
  if (!telemetry_error.empty()) throw std::runtime_error("telemetry thread: " + telemetry_error);
  return report;
}

}  // namespace hesa

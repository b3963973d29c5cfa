// The parts the shells plug into the loop driver (controller/runtime/loop_driver.hpp) that are
// not tied to one source of samples: the scripted operator, the actuator sinks, and the run
// recording (raw log, tick log, replay-out, event log).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/support/operator_script.hpp"
#include "common/tick.hpp"
#include "controller/runtime/loop_driver.hpp"
#include "drivers/can/actuator_bus.hpp"
#include "drivers/log/event_log.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/raw_reorder.hpp"
#include "drivers/log/replay_out.hpp"
#include "drivers/log/tick_log.hpp"

namespace hesa {

/// The scripted operator of simulated runs and replays: link always alive, "assist" pressed in
/// standby (AssistOperator) when `assist`, optionally one reset edge at a time, and the
/// emergency-stop level and reset toggle of `hesa run`'s signals.
class ScriptedOperator final : public runtime::OperatorSource {
 public:
  struct Options {
    std::int64_t ticks_per_s = 500;
    bool assist = true;
    std::int64_t reset_at_ns = -1;  ///< one reset edge on the first tick at or after this time
    const std::atomic<bool>* emergency_stop = nullptr;  ///< level
    const std::atomic<bool>* reset_toggle = nullptr;    ///< each change is one reset edge
  };
  explicit ScriptedOperator(const Options& options) noexcept
      : options_(options), assist_(options.ticks_per_s) {}
  void command(std::int64_t now_ns, const TickOutput& last, OperatorCommand& op) noexcept override;

 private:
  Options options_;
  AssistOperator assist_;
  bool reset_sent_ = false;
  bool last_toggle_ = false;
};

/// No drives: no feedback, the bus reported active.
class NoActuators final : public runtime::ActuatorSink {
 public:
  void feedback(TickInput& in) noexcept override;
  void enable(std::int64_t) noexcept override {}
  void disable(std::int64_t) noexcept override {}
  void command(const std::array<double, kSideCount>&, std::int64_t) noexcept override {}
};

/// `hesa replay --assist`: the configured drives modelled as ideal, enabled when commanded and
/// reading back the previous tick's torque, so a replay shows what the controller commands.
class IdealDrives final : public runtime::ActuatorSink {
 public:
  explicit IdealDrives(const std::array<bool, kSideCount>& present) noexcept : present_(present) {}
  void feedback(TickInput& in) noexcept override;
  void enable(std::int64_t) noexcept override { enabled_ = true; }
  void disable(std::int64_t) noexcept override { enabled_ = false; }
  void command(const std::array<double, kSideCount>& torque_nm, std::int64_t) noexcept override {
    torque_nm_ = torque_nm;
  }

 private:
  std::array<bool, kSideCount> present_;
  std::array<double, kSideCount> torque_nm_{};
  bool enabled_ = false;
};

/// Drives on a CAN bus (emulated or real) through can::ActuatorBus. `poll`: read the bus's
/// replies at each tick (real drives; the simulated plant polls in its own step).
class BusActuators final : public runtime::ActuatorSink {
 public:
  BusActuators(can::ActuatorBus& bus, bool poll) noexcept : bus_(bus), poll_(poll) {}
  void feedback(TickInput& in) noexcept override;
  void enable(std::int64_t now_ns) noexcept override { bus_.enable_all(now_ns); }
  void disable(std::int64_t now_ns) noexcept override { bus_.disable_all(now_ns); }
  void command(const std::array<double, kSideCount>& torque_nm,
               std::int64_t now_ns) noexcept override {
    bus_.command(torque_nm, now_ns);
  }

 private:
  can::ActuatorBus& bus_;
  bool poll_;
};

/// Where a recording goes ("" = that file is not written).
struct RecordingPaths {
  std::string raw_log, tick_log, replay_out, event_log;
};

/// The recording of a run: the raw log in time order (drivers/log/raw_reorder.hpp), the tick
/// log, replay-out and the event log. A sample that arrives behind rows already written is left
/// out and counted, and the tick log ends there; a raw-log write refused (out-of-order stamps
/// of an injected time jump) ends the raw and tick logs; both are said in notes().
///
/// Storage faults (S38): no call throws after construction. A write or flush that fails (disk
/// full, I/O error, a vanished file) stops the whole recording at once -- every file is closed
/// as it is, what was written stays readable up to that row -- and failed() says which file,
/// at which tick and why; the caller stops the run.
class Recording {
 public:
  /// Opens every file (throws std::runtime_error naming the file that cannot be written).
  /// `reorder`: a live run's batches, put into time order through a hold buffer; without it
  /// (simulated time, where each tick's samples are exactly those that arrived since the
  /// previous tick) each tick's samples are written at once in stamp order.
  Recording(const RecordingPaths& paths, const log::RawLogWriterConfig& raw_config, bool reorder);
  void write(const TickInput& in, const TickOutput& out) noexcept;
  /// At least once a second on a live run (S32).
  void flush() noexcept;
  /// End of the run: writes the samples still held, flushes.
  void finish(std::uint64_t tick) noexcept;
  std::uint64_t rows() const noexcept { return rows_; }
  const std::string& notes() const noexcept { return notes_; }
  /// The recording stopped on a storage fault.
  bool failed() const noexcept { return !failure_.empty(); }
  /// "raw.csv: write failed at tick 5012: No space left on device" ("" while it works).
  const std::string& failure() const noexcept { return failure_; }
  int failure_errno() const noexcept { return failure_errno_; }
  /// Fault injection (the simulator's storage faults): the recording fails as a write that
  /// returned `error` would make it fail.
  void inject_failure(std::uint64_t tick, int error) noexcept {
    storage_failed(paths_.raw_log.empty() ? paths_.tick_log : paths_.raw_log, tick,
                   "write failed (injected storage fault)", error);
  }

 private:
  void write_raw(std::uint64_t tick, bool all);
  void raw_failed(std::uint64_t tick, const std::string& why) noexcept;
  void storage_failed(const std::string& path, std::uint64_t tick, const char* what,
                      int error) noexcept;
  /// Runs `write`; a storage fault stops the recording. Returns the message of a refused row
  /// (std::invalid_argument: not a storage fault), nullopt otherwise.
  template <typename Write>
  std::optional<std::string> guarded(const std::string& path, std::uint64_t tick,
                                     Write&& write) noexcept;

  RecordingPaths paths_;
  std::ofstream raw_file_, tick_file_, out_file_, event_file_;
  std::unique_ptr<log::RawLogWriter> raw_;
  std::unique_ptr<log::TickLogWriter> ticks_;
  std::unique_ptr<log::ReplayOutWriter> out_;
  std::unique_ptr<log::EventLogWriter> events_;
  log::RawReorderBuffer reorder_;
  bool reordering_;
  std::uint64_t rows_ = 0;
  std::string notes_;
  std::string failure_;
  int failure_errno_ = 0;
};

/// A Recording as a tick observer (simulated time: written on the loop's own thread). Sets
/// `failed` when the recording stops on a storage fault (the loop's stop rule watches it).
/// `inject_at_ns` >= 0: from that tick time on the recording fails with `inject_errno` (the
/// simulator's storage faults).
class RecordingObserver final : public runtime::TickObserver {
 public:
  RecordingObserver(Recording& recording, std::atomic<bool>& failed, std::int64_t inject_at_ns = -1,
                    int inject_errno = 0) noexcept
      : recording_(recording),
        failed_(failed),
        inject_at_ns_(inject_at_ns),
        inject_errno_(inject_errno) {}
  void on_tick(const TickInput& in, const TickOutput& out) override {
    if (inject_at_ns_ >= 0 && in.stamp_ns >= inject_at_ns_ && !recording_.failed()) {
      recording_.inject_failure(out.tick, inject_errno_);
    }
    recording_.write(in, out);
    if (recording_.failed()) failed_.store(true, std::memory_order_relaxed);
  }

 private:
  Recording& recording_;
  std::atomic<bool>& failed_;
  std::int64_t inject_at_ns_;
  int inject_errno_;
};

/// Opens `path` for writing, truncating it; throws std::runtime_error naming it.
std::ofstream open_output(const std::string& path);

}  // namespace hesa

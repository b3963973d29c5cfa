// The one loop of every shell (`hesa run`, `hesa sim`, `hesa replay`): each tick takes its time
// from a clock, the device samples stamped at or before that time from a sample source, the
// drives' feedback from an actuator sink and the operator's command, runs Cycle::step, sends
// the commands back to the sink and hands the tick to its observers (recording, telemetry,
// summaries). The shells only choose the parts:
//
// | shell                         | clock            | sample source     | actuator sink      |
// |-------------------------------|------------------|-------------------|--------------------|
// | hesa run, real devices        | real time        | device readers    | CAN drives or none |
// | hesa run, simulated devices   | real time        | simulated wearer  | emulated drives    |
// | hesa sim                      | simulated time   | simulated wearer  | emulated drives    |
// | hesa replay                   | simulated time   | raw-log file      | ideal drives, none |
// | hesa replay --ticks           | recorded ticks   | raw-log file      | recorded feedback  |
//
// Nothing here allocates after construction; with rt-safe parts a tick makes no system call
// but the parts' own (the real clock's sleep, the CAN write).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>

#include "common/tick.hpp"
#include "controller/cycle.hpp"

namespace hesa::runtime {

/// The time of one tick, and whether the tick before it ended after its deadline (S11).
struct TickTime {
  std::int64_t now_ns = 0;
  bool previous_overran = false;
};

/// When the next tick runs: simulated time advances at once, real time sleeps until the next
/// deadline, a recorded run takes its recorded tick times.
class TickClock {
 public:
  virtual ~TickClock() = default;
  /// The next tick's time; false when there are no more ticks.
  virtual bool next(TickTime& t) = 0;
  /// Called once the tick's commands are with the actuator sink (timing statistics).
  virtual void commands_sent() noexcept {}
  /// Called at the end of the tick, after the observers.
  virtual void tick_done() noexcept {}
};

/// Where the device samples come from: simulated wearer, raw-log file, device readers.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// Appends to in.devices every sample stamped at or before in.stamp_ns that was not handed out
  /// before (oldest first; a full batch counts the rest in DeviceBatch::dropped). A live source
  /// never throws; a file source throws on a malformed file.
  virtual void read(TickInput& in) = 0;
  /// True once the source has nothing more to hand out (the end of a log); a live source never
  /// ends.
  virtual bool ended() const noexcept { return false; }
};

/// The hip drives: emulated, real CAN drives, modelled as ideal, recorded, or none.
class ActuatorSink {
 public:
  virtual ~ActuatorSink() = default;
  /// Fills in.actuators and in.bus for the tick at in.stamp_ns.
  virtual void feedback(TickInput& in) noexcept = 0;
  virtual void enable(std::int64_t now_ns) noexcept = 0;
  virtual void disable(std::int64_t now_ns) noexcept = 0;
  /// The tick's torque commands (joint coordinates, N·m).
  virtual void command(const std::array<double, kSideCount>& torque_nm,
                       std::int64_t now_ns) noexcept = 0;
};

/// The operator: scripted (simulation, replay), recorded, signals or the operator station.
class OperatorSource {
 public:
  virtual ~OperatorSource() = default;
  /// The command for the tick about to run at now_ns; `last` is the previous tick's output.
  virtual void command(std::int64_t now_ns, const TickOutput& last,
                       OperatorCommand& op) noexcept = 0;
};

/// Changes what the tick hands the Cycle after every part has filled it (fault injection).
class TickInputHook {
 public:
  virtual ~TickInputHook() = default;
  virtual void adjust(TickInput& in) noexcept = 0;
};

/// Sees every tick after its commands were sent: recording, telemetry, summaries. An observer
/// on a live run must not block (it hands the tick to another thread).
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const TickInput& in, const TickOutput& out) = 0;
};

struct LoopParts {
  TickClock* clock = nullptr;
  SampleSource* source = nullptr;
  ActuatorSink* actuators = nullptr;
  OperatorSource* op = nullptr;
  TickInputHook* hook = nullptr;  ///< may be null
  std::span<TickObserver* const> observers;
};

/// How run() ended.
enum class LoopEnd : std::uint8_t {
  kClockEnded,        ///< the clock had no more ticks (end of a simulation or a tick log)
  kSourceEnded,       ///< the sample source had nothing more (end of a raw log)
  kWoundDown,         ///< stop requested: assistance released, torque zero, drives disabled
  kWindDownTimedOut,  ///< stop requested: the wind-down time passed, drives disabled
};

/// When run() stops: flags set from another thread (a signal, a failed recording), a tick time,
/// or neither. On a stop the operator's assist request is withdrawn and the loop goes on until
/// the mode has left assist and both torque commands are zero, or wind_down_s has passed; then
/// the drives are disabled.
struct StopRule {
  std::array<const std::atomic<bool>*, 2> flags{};  ///< any set: stop (null: unused)
  std::int64_t at_ns = INT64_MAX;
  double wind_down_s = 0.0;
  bool requested() const noexcept {
    for (const std::atomic<bool>* f : flags) {
      if (f != nullptr && f->load(std::memory_order_relaxed)) return true;
    }
    return false;
  }
};

class LoopDriver {
 public:
  /// Not rt-safe (allocates the tick's buffers). Every part but the hook must be set; `cycle`
  /// and the parts must outlive the driver.
  LoopDriver(controller::Cycle& cycle, const LoopParts& parts);

  /// One tick at `t`: read, step, command, observe.
  void tick(const TickTime& t);
  /// Ticks until the clock or the source ends, or `stop` asks to stop.
  LoopEnd run(const StopRule& stop = {});

  /// Withdraws (true) or restores the operator's assist request from the next tick on.
  void release_assist(bool release) noexcept { release_ = release; }
  /// Zero torque and the drives disabled now.
  void disable_drives(std::int64_t now_ns) noexcept;

  const TickInput& input() const noexcept { return *in_; }
  const TickOutput& output() const noexcept { return *out_; }
  std::uint64_t ticks() const noexcept { return ticks_; }
  controller::Cycle& cycle() noexcept { return cycle_; }

 private:
  bool wound_down() const noexcept;

  controller::Cycle& cycle_;
  LoopParts parts_;
  std::unique_ptr<TickInput> in_;
  std::unique_ptr<TickOutput> out_;
  std::uint64_t ticks_ = 0;
  bool drives_on_ = false;
  bool release_ = false;
};

/// Simulated time: ticks at start_ns + k·period_ns for k < ticks, as fast as they run.
class SimulatedClock final : public TickClock {
 public:
  SimulatedClock(std::int64_t start_ns, std::int64_t period_ns,
                 std::uint64_t ticks = UINT64_MAX) noexcept
      : start_ns_(start_ns), period_ns_(period_ns), ticks_(ticks) {}
  bool next(TickTime& t) noexcept override;
  std::uint64_t ticks_done() const noexcept { return k_; }

 private:
  std::int64_t start_ns_;
  std::int64_t period_ns_;
  std::uint64_t ticks_;
  std::uint64_t k_ = 0;
};

}  // namespace hesa::runtime

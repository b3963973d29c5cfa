#include "controller/runtime/loop_driver.hpp"

#include <cmath>
#include <stdexcept>

namespace hesa::runtime {

LoopDriver::LoopDriver(controller::Cycle& cycle, const LoopParts& parts)
    : cycle_(cycle),
      parts_(parts),
      in_(std::make_unique<TickInput>()),
      out_(std::make_unique<TickOutput>()) {
  if (parts_.clock == nullptr || parts_.source == nullptr || parts_.actuators == nullptr ||
      parts_.op == nullptr) {
    throw std::invalid_argument("LoopDriver: clock, sample source, actuators and operator");
  }
}

void LoopDriver::tick(const TickTime& t) {
  TickInput& in = *in_;
  for (DeviceBatch& b : in.devices) {
    b.count = 0;
    b.dropped = 0;
  }
  in.stamp_ns = t.now_ns;
  in.previous_tick_overran = t.previous_overran;
  parts_.source->read(in);
  parts_.actuators->feedback(in);
  in.op = OperatorCommand{};
  parts_.op->command(in.stamp_ns, *out_, in.op);
  if (release_) in.op.assist = false;
  if (parts_.hook != nullptr) parts_.hook->adjust(in);

  cycle_.step(in, *out_);

  const TickOutput& out = *out_;
  if (out.drives_enabled && !drives_on_) parts_.actuators->enable(in.stamp_ns);
  if (!out.drives_enabled && drives_on_) parts_.actuators->disable(in.stamp_ns);
  drives_on_ = out.drives_enabled;
  std::array<double, kSideCount> torque{};
  for (std::size_t s = 0; s < kSideCount; ++s) torque[s] = out.legs[s].torque_command_nm;
  parts_.actuators->command(torque, in.stamp_ns);
  parts_.clock->commands_sent();

  ++ticks_;
  for (TickObserver* o : parts_.observers) o->on_tick(in, out);
  parts_.clock->tick_done();
}

bool LoopDriver::wound_down() const noexcept {
  const TickOutput& out = *out_;
  return out.mode != Mode::kAssist && out.legs[0].torque_command_nm == 0.0 &&
         out.legs[1].torque_command_nm == 0.0;
}

LoopEnd LoopDriver::run(const StopRule& stop) {
  bool stopping = false;
  std::int64_t give_up_ns = 0;
  for (;;) {
    if (parts_.source->ended()) return LoopEnd::kSourceEnded;
    TickTime t;
    if (!parts_.clock->next(t)) return LoopEnd::kClockEnded;
    if (!stopping && (stop.requested() || t.now_ns >= stop.at_ns)) {
      stopping = true;
      release_ = true;
      give_up_ns = t.now_ns + static_cast<std::int64_t>(std::llround(stop.wind_down_s * 1e9));
    }
    tick(t);
    if (stopping && (wound_down() || t.now_ns >= give_up_ns)) {
      const bool clean = wound_down();
      disable_drives(t.now_ns);
      return clean ? LoopEnd::kWoundDown : LoopEnd::kWindDownTimedOut;
    }
  }
}

void LoopDriver::disable_drives(std::int64_t now_ns) noexcept {
  parts_.actuators->command({}, now_ns);
  parts_.actuators->disable(now_ns);
  drives_on_ = false;
}

bool SimulatedClock::next(TickTime& t) noexcept {
  if (k_ >= ticks_) return false;
  t.now_ns = start_ns_ + static_cast<std::int64_t>(k_) * period_ns_;
  t.previous_overran = false;
  ++k_;
  return true;
}

}  // namespace hesa::runtime

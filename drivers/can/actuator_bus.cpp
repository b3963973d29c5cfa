#include "drivers/can/actuator_bus.hpp"

namespace hesa::can {

FrameOwner ActuatorBus::dispatch(const CanFrame& frame, std::int64_t now_ns) noexcept {
  for (Actuator* a : actuators_) {
    if (a == nullptr) continue;
    const FrameOwner o = a->handle_frame(frame, now_ns);
    if (o != FrameOwner::kNotMine) return o;
  }
  // Our own SYNC / heartbeat / NMT echoed back are not received (no RECV_OWN_MSGS); anything
  // else nobody claims comes from an unexpected node (S29).
  ++unclaimed_total_;
  ++unclaimed_since_feedback_;
  last_unclaimed_ = frame;
  return FrameOwner::kRejected;
}

std::size_t ActuatorBus::poll(std::int64_t now_ns) noexcept {
  std::size_t n = 0;
  CanFrame f;
  while (bus_.receive(f, 0)) {
    dispatch(f, now_ns);
    ++n;
  }
  return n;
}

void ActuatorBus::feedback(std::array<ActuatorFeedback, kSideCount>& out,
                           std::int64_t now_ns) noexcept {
  for (std::size_t i = 0; i < kSideCount; ++i) {
    if (actuators_[i] == nullptr) {
      out[i] = ActuatorFeedback{};
      continue;
    }
    out[i] = actuators_[i]->feedback(now_ns);
    out[i].rejected_frames += unclaimed_since_feedback_;
  }
  unclaimed_since_feedback_ = 0;
}

void ActuatorBus::command(const std::array<double, kSideCount>& torque,
                          std::int64_t now_ns) noexcept {
  for (std::size_t i = 0; i < kSideCount; ++i) {
    if (actuators_[i] != nullptr) actuators_[i]->command_torque(torque[i], now_ns);
  }
  if (master_ != nullptr) master_->tick(now_ns);
}

void ActuatorBus::enable_all(std::int64_t now_ns) noexcept {
  for (Actuator* a : actuators_) {
    if (a != nullptr) a->enable(now_ns);
  }
}

void ActuatorBus::disable_all(std::int64_t now_ns) noexcept {
  for (Actuator* a : actuators_) {
    if (a != nullptr) a->disable(now_ns);
  }
}

}  // namespace hesa::can

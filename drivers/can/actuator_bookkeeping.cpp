#include "drivers/can/actuator_bookkeeping.hpp"

#include <cmath>

namespace hesa::can {

void ActuatorBookkeeping::send(const CanFrame& frame, std::int64_t now_ns) noexcept {
  const TxResult r = bus_.send(frame);
  status_.last_sent = frame;
  status_.last_tx_ns = now_ns;
  if (r == TxResult::kOk) {
    ++status_.tx_frames;
  } else {
    ++status_.tx_failures;
  }
}

FrameOwner ActuatorBookkeeping::reject(const CanFrame& frame, Reject why) noexcept {
  status_.frames.add(why);
  status_.last_rejected = frame;
  status_.last_reject = why;
  ++rejected_since_feedback_;
  return FrameOwner::kRejected;
}

void ActuatorBookkeeping::accept_reply(const CanFrame& frame, std::int64_t now_ns) noexcept {
  accept(frame, now_ns);
  if (last_command_ns_ >= 0) {
    status_.round_trip_ns = now_ns - last_command_ns_;
    last_command_ns_ = -1;
  }
}

double ActuatorBookkeeping::bound_joint_torque(double joint_torque_nm,
                                               double torque_max_nm) noexcept {
  if (!std::isfinite(joint_torque_nm)) {
    ++status_.non_finite_commands;
    return 0.0;
  }
  if (std::fabs(joint_torque_nm) > torque_max_nm) {
    ++status_.clamped_commands;
    return std::copysign(torque_max_nm, joint_torque_nm);
  }
  return joint_torque_nm;
}

void ActuatorBookkeeping::finish_feedback(ActuatorFeedback& fb, bool enabled) noexcept {
  fb.enabled = enabled;
  fb.drive_fault = status_.drive_fault;
  fb.error_code = status_.error_code;
  fb.rejected_frames = rejected_since_feedback_;
  rejected_since_feedback_ = 0;
}

std::string ActuatorBookkeeping::diagnostic(const char* head,
                                            const std::string& protocol_part) const {
  std::string s = head;
  if (reason_[0] != '\0') {
    s += reason_;
    s += "; ";
  }
  s += protocol_part;
  return s + describe_status(status_, last_now_ns_);
}

}  // namespace hesa::can

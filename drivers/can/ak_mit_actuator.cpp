#include "drivers/can/ak_mit_actuator.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::can {

AkMitActuator::AkMitActuator(CanBus& bus, const AkMitDriveConfig& drive,
                             const AkModelRanges& ranges, const TransmissionConfig& transmission,
                             const ActuatorLimits& limits)
    : bus_(bus),
      drive_(drive),
      ranges_(ranges.ranges()),
      transmission_(transmission),
      limits_(limits),
      motor_id_(static_cast<std::uint8_t>(drive.motor_id)),
      expect_{static_cast<std::uint32_t>(drive.reply_can_id), motor_id_},
      startup_timeout_ns_(s_to_ns(drive.startup_timeout_s)),
      feedback_timeout_ns_(s_to_ns(limits.feedback_timeout_s)) {
  if (drive.motor_id < 1 || drive.motor_id > 0x7F) {
    throw std::invalid_argument("AK motor_id " + std::to_string(drive.motor_id) +
                                " outside 1..127 (can.actuators.*.ak_mit.motor_id)");
  }
  if (drive.reply_can_id == drive.motor_id) {
    throw std::invalid_argument("AK reply_can_id equals motor_id " +
                                std::to_string(drive.motor_id) +
                                ": commands and replies would be indistinguishable");
  }
  if (!(limits.torque_max_nm > 0.0) || !(transmission.gear_ratio > 0.0)) {
    throw std::invalid_argument("AkMitActuator: torque_max_nm and gear_ratio must be > 0");
  }
  if (drive.feedback == 1 && !(drive.torque_constant_nm_a > 0.0)) {
    throw std::invalid_argument(
        "AK feedback = current needs torque_constant_nm_a > 0 (can.actuators.*.ak_mit)");
  }
}

void AkMitActuator::send(const CanFrame& f, std::int64_t now_ns) noexcept {
  const TxResult r = bus_.send(f);
  status_.last_sent = f;
  status_.last_tx_ns = now_ns;
  if (r == TxResult::kOk) {
    ++status_.tx_frames;
  } else {
    ++status_.tx_failures;
  }
}

void AkMitActuator::enable(std::int64_t now_ns) noexcept {
  last_now_ns_ = now_ns;
  status_.state = ActuatorState::kStarting;
  status_.drive_fault = false;
  status_.error_code = 0;
  have_reply_ = false;
  start_ns_ = now_ns;
  reason_ = "waiting for the reply to enter-motor-mode";
  send(encode_ak_special(motor_id_, AkSpecial::kEnterMotorMode), now_ns);
  last_command_ns_ = now_ns;
}

void AkMitActuator::disable(std::int64_t now_ns) noexcept {
  last_now_ns_ = now_ns;
  if (status_.state != ActuatorState::kDisabled) {
    send(encode_mit_command(motor_id_, MitCommand{}, ranges_), now_ns);
    send(encode_ak_special(motor_id_, AkSpecial::kExitMotorMode), now_ns);
  }
  status_.state = ActuatorState::kDisabled;
  status_.last_motor_torque_command_nm = 0.0;
  reason_ = "disabled by the host";
}

bool AkMitActuator::set_zero(std::int64_t now_ns) noexcept {
  if (status_.state != ActuatorState::kDisabled) return false;
  send(encode_ak_special(motor_id_, AkSpecial::kSetZero), now_ns);
  return true;
}

void AkMitActuator::check_timeout(std::int64_t now_ns) noexcept {
  if (status_.state == ActuatorState::kStarting && now_ns - start_ns_ > startup_timeout_ns_) {
    status_.state = ActuatorState::kNoResponse;
    reason_ = "no valid reply to enter-motor-mode within the start-up timeout";
  } else if (status_.state == ActuatorState::kEnabled || status_.state == ActuatorState::kFault) {
    if (now_ns - status_.last_rx_ns > feedback_timeout_ns_) {
      status_.state = ActuatorState::kNoResponse;
      reason_ = "replies stopped for longer than the feedback timeout";
    }
  }
}

void AkMitActuator::command_torque(double joint_torque_nm, std::int64_t now_ns) noexcept {
  last_now_ns_ = now_ns;
  check_timeout(now_ns);
  double motor_nm = 0.0;
  if (status_.state == ActuatorState::kEnabled) {
    double joint = joint_torque_nm;
    if (!std::isfinite(joint)) {
      ++status_.non_finite_commands;
      joint = 0.0;
    } else if (std::fabs(joint) > limits_.torque_max_nm) {
      ++status_.clamped_commands;
      joint = std::copysign(limits_.torque_max_nm, joint);
    }
    motor_nm = transmission_.motor_torque_nm(joint);
  } else if (status_.state == ActuatorState::kDisabled) {
    return;  // power stage off: nothing to keep alive
  }
  // Starting, fault, no response: keep commanding zero torque every tick (S13, S15).
  MitCommand c;
  c.torque_nm = motor_nm;
  std::uint8_t flags = 0;
  const CanFrame f = encode_mit_command(motor_id_, c, ranges_, &flags);
  if ((flags & kAkClampedTorque) != 0) ++status_.clamped_commands;
  status_.last_motor_torque_command_nm = std::fmax(
      ranges_.torque_min_nm, std::fmin(ranges_.torque_max_nm, motor_nm));
  send(f, now_ns);
  if (last_command_ns_ < 0) last_command_ns_ = now_ns;
}

FrameOwner AkMitActuator::handle_frame(const CanFrame& frame, std::int64_t now_ns) noexcept {
  last_now_ns_ = now_ns;
  if (frame.id != expect_.reply_can_id || frame.extended || frame.error) {
    return FrameOwner::kNotMine;
  }
  MitReply r;
  const Reject why = decode_mit_reply(frame, expect_, ranges_, r);
  if (why == Reject::kWrongNode) return FrameOwner::kNotMine;  // another motor on the shared id
  if (why == Reject::kNone) {
    const double temperature_c = r.temperature_raw + drive_.temperature_offset_c;
    if (temperature_c < -60.0 || temperature_c > 200.0) {
      status_.frames.add(Reject::kOutOfRange);
      status_.last_rejected = frame;
      status_.last_reject = Reject::kOutOfRange;
      ++rejected_since_feedback_;
      return FrameOwner::kRejected;
    }
  } else {
    status_.frames.add(why);
    status_.last_rejected = frame;
    status_.last_reject = why;
    ++rejected_since_feedback_;
    return FrameOwner::kRejected;
  }
  status_.frames.add(Reject::kNone);
  status_.last_accepted = frame;
  status_.last_rx_ns = now_ns;
  if (last_command_ns_ >= 0) {
    status_.round_trip_ns = now_ns - last_command_ns_;
    last_command_ns_ = -1;
  }
  reply_ = r;
  have_reply_ = true;
  fresh_ = true;
  if (r.error_code != 0) {
    status_.drive_fault = true;
    status_.error_code = r.error_code;
    if (status_.state != ActuatorState::kDisabled) {
      status_.state = ActuatorState::kFault;
      reason_ = "the drive reported an error code";
    }
  } else if (status_.state == ActuatorState::kStarting) {
    status_.state = ActuatorState::kEnabled;
    reason_ = "";
  }
  return FrameOwner::kAccepted;
}

ActuatorFeedback AkMitActuator::feedback(std::int64_t now_ns) noexcept {
  last_now_ns_ = now_ns;
  ActuatorFeedback fb;
  fb.present = true;
  fb.fresh = fresh_;
  fb.stamp_ns = status_.last_rx_ns;
  if (have_reply_) {
    double torque = reply_.torque_nm;
    if (drive_.feedback == 1) torque *= drive_.torque_constant_nm_a;
    fb.position_rad = transmission_.joint_angle_rad(reply_.position_rad);
    fb.velocity_rad_s = transmission_.joint_velocity_rad_s(reply_.velocity_rad_s);
    fb.torque_nm = transmission_.joint_torque_nm(torque);
    fb.temperature_c = reply_.temperature_raw + drive_.temperature_offset_c;
  }
  fb.enabled = status_.state == ActuatorState::kEnabled;
  fb.drive_fault = status_.drive_fault;
  fb.error_code = status_.error_code;
  fb.rejected_frames = rejected_since_feedback_;
  fresh_ = false;
  rejected_since_feedback_ = 0;
  return fb;
}

std::string AkMitActuator::diagnostic() const {
  static constexpr const char* kErrors[] = {"none",          "over-temperature",
                                            "over-current",  "over-voltage",
                                            "under-voltage", "encoder",
                                            "phase-current unbalance"};
  char head[200];
  std::snprintf(head, sizeof head, "%s motor %u (ak_mit, commands on 0x%03X, replies on 0x%03X): ",
                kAkModelNames[drive_.model < kAkModelCount ? drive_.model : 0].data(),
                static_cast<unsigned>(motor_id_), static_cast<unsigned>(motor_id_),
                static_cast<unsigned>(expect_.reply_can_id));
  std::string s = head;
  if (reason_[0] != '\0') {
    s += reason_;
    s += "; ";
  }
  if (status_.drive_fault && status_.error_code <= kAkMaxErrorCode) {
    s += std::string("drive error ") + kErrors[status_.error_code] + "; ";
  }
  return s + describe_status(status_, last_now_ns_);
}

}  // namespace hesa::can

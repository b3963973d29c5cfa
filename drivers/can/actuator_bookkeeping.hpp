// The bookkeeping every Actuator does the same way, whatever its protocol (AkMitActuator,
// Cia402Actuator): the ActuatorStatus counters of what was sent, accepted and rejected (S29), the
// rejected frames since the last feedback, the command → reply round trip, the joint torque
// bound (S1, S3), the state with the reason it was entered, and the common ends of feedback()
// and diagnostic(). The protocol classes keep only what their protocol decides.
#pragma once

#include <cstdint>
#include <string>

#include "common/tick.hpp"
#include "drivers/can/actuator.hpp"
#include "drivers/can/bus.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/can/reject.hpp"
#include "drivers/can/transmission.hpp"

namespace hesa::can {

/// What every actuator's constructor requires: a positive torque bound and gear ratio (each
/// constructor throws its own message when not).
inline bool limits_and_ratio_positive(const ActuatorLimits& limits,
                                      const TransmissionConfig& transmission) noexcept {
  return limits.torque_max_nm > 0.0 && transmission.gear_ratio > 0.0;
}

class ActuatorBookkeeping {
 public:
  explicit ActuatorBookkeeping(CanBus& bus) noexcept : bus_(bus) {}

  const ActuatorStatus& status() const noexcept { return status_; }
  ActuatorStatus& status() noexcept { return status_; }
  ActuatorState state() const noexcept { return status_.state; }

  /// Remembers the time of the latest call (the "… ms ago" of diagnostic()). rt-safe.
  void note_time(std::int64_t now_ns) noexcept { last_now_ns_ = now_ns; }
  /// Enters a state and says why (diagnostic). rt-safe.
  void enter(ActuatorState state, const char* reason) noexcept {
    status_.state = state;
    reason_ = reason;
  }
  /// A new reason for the same state (a start-up stage). rt-safe.
  void set_reason(const char* reason) noexcept { reason_ = reason; }
  /// enable(): kStarting, the drive fault latch cleared. rt-safe.
  void start(const char* reason) noexcept {
    status_.state = ActuatorState::kStarting;
    status_.drive_fault = false;
    status_.error_code = 0;
    reason_ = reason;
  }
  /// disable(): kDisabled, no torque commanded. rt-safe.
  void disabled() noexcept {
    status_.state = ActuatorState::kDisabled;
    status_.last_motor_torque_command_nm = 0.0;
    reason_ = "disabled by the host";
  }

  /// Sends one frame and counts it (last_sent, last_tx_ns, tx_frames or tx_failures). rt-safe.
  void send(const CanFrame& frame, std::int64_t now_ns) noexcept;
  /// The tx time of the command a reply will answer: from now on (restart), or only when no
  /// command is waiting for its reply. rt-safe.
  void restart_round_trip(std::int64_t now_ns) noexcept { last_command_ns_ = now_ns; }
  void command_sent(std::int64_t now_ns) noexcept {
    if (last_command_ns_ < 0) last_command_ns_ = now_ns;
  }

  /// A frame of this drive refused (S29): counted by reason, kept as last_rejected, reported in
  /// the next feedback. rt-safe.
  FrameOwner reject(const CanFrame& frame, Reject why) noexcept;
  /// An accepted frame that says nothing about the drive's liveness (counted only). rt-safe.
  void count_accepted() noexcept { status_.frames.add(Reject::kNone); }
  /// An accepted frame kept as last_accepted. rt-safe.
  void accept(const CanFrame& frame) noexcept {
    count_accepted();
    status_.last_accepted = frame;
  }
  /// An accepted frame that shows the drive is alive (last_rx_ns, the feedback timeout). rt-safe.
  void accept(const CanFrame& frame, std::int64_t now_ns) noexcept {
    accept(frame);
    status_.last_rx_ns = now_ns;
  }
  /// An accepted reply to the command: also the round trip from that command. rt-safe.
  void accept_reply(const CanFrame& frame, std::int64_t now_ns) noexcept;

  /// The joint torque to command (S1 bound by torque_max_nm, S3 non-finite → 0), counted in
  /// clamped_commands / non_finite_commands. rt-safe.
  double bound_joint_torque(double joint_torque_nm, double torque_max_nm) noexcept;

  /// The fields of ActuatorFeedback that come from the status (enabled, drive fault, error
  /// code, rejected frames since the last feedback); restarts the rejected count. rt-safe.
  void finish_feedback(ActuatorFeedback& feedback, bool enabled) noexcept;

  /// diagnostic(): `head` (which drive, which ids), the reason of the state, `protocol_part`
  /// (what only the protocol knows, each item ending in "; "), then describe_status(). Not
  /// rt-safe (builds a string).
  std::string diagnostic(const char* head, const std::string& protocol_part) const;

 private:
  CanBus& bus_;
  ActuatorStatus status_;
  std::int64_t last_command_ns_ = -1;  ///< tx time of the command not yet answered
  std::int64_t last_now_ns_ = 0;
  std::uint32_t rejected_since_feedback_ = 0;
  const char* reason_ = "";  ///< why the state was entered (diagnostic)
};

}  // namespace hesa::can

// One interface for a hip drive, whatever its protocol (AkMitActuator, Cia402Actuator). Used by
// the controller's command stage (through ActuatorBus) and by the closed-loop simulator. Time is
// injected (now_ns); nothing here reads a clock.
//
// Per tick: bus.poll(now) hands every received frame to handle_frame(); feedback(now) gives the
// ActuatorFeedback for TickInput; after Cycle::step, command_torque() sends the tick's frames
// (S15: a command every tick, also while starting).
#pragma once

#include <cstdint>
#include <string>

#include "common/tick.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/can/reject.hpp"

namespace hesa::can {

/// From the SafetyConfig (S1 torque_max_nm, S12 stream_timeout_s).
struct ActuatorLimits {
  double torque_max_nm = 0.0;       ///< joint torque bound applied before any frame is packed
  double feedback_timeout_s = 0.02; ///< no accepted feedback for longer: kNoResponse
};

enum class ActuatorState : std::uint8_t {
  kDisabled = 0,  ///< power stage off (not started, or disable() called)
  kStarting,      ///< start-up sequence in progress
  kEnabled,       ///< torque commands are applied
  kFault,         ///< the drive reported a fault / EMCY (latched until disable + enable)
  kNoResponse,    ///< the drive stopped answering (or never did); latched until disable + enable
  kStartFailed,   ///< the drive refused a start-up step (SDO abort, wrong mode, ...)
};
const char* actuator_state_name(ActuatorState s) noexcept;

enum class FrameOwner : std::uint8_t {
  kNotMine = 0,  ///< not this drive's identifier: offer it to the next actuator
  kAccepted,     ///< decoded and used
  kRejected,     ///< this drive's identifier but refused (S29): counted, not used
};

struct ActuatorStatus {
  ActuatorState state = ActuatorState::kDisabled;
  bool drive_fault = false;
  std::uint32_t error_code = 0;    ///< AK error byte or CiA 301 EMCY code
  std::int64_t last_tx_ns = 0;
  std::int64_t last_rx_ns = 0;     ///< last accepted frame
  std::int64_t round_trip_ns = -1; ///< last command → reply (AK) or SYNC → TPDO (CiA 402)
  CanFrame last_sent;
  CanFrame last_accepted;
  CanFrame last_rejected;
  Reject last_reject = Reject::kNone;
  RejectCounters frames;           ///< accepted and rejected, by reason (S29)
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_failures = 0;   ///< queue full or error
  std::uint64_t non_finite_commands = 0;  ///< S3: replaced by zero torque
  std::uint64_t clamped_commands = 0;     ///< bounded by the limit or the drive's range
  double last_motor_torque_command_nm = 0.0;
};

class Actuator {
 public:
  virtual ~Actuator() = default;
  /// Starts the start-up sequence (non-blocking; it progresses in handle_frame/command_torque).
  /// Also the only way out of kFault / kNoResponse / kStartFailed (S14: explicit). rt-safe.
  virtual void enable(std::int64_t now_ns) noexcept = 0;
  /// Zero torque, then the power stage off. rt-safe.
  virtual void disable(std::int64_t now_ns) noexcept = 0;
  /// Once per tick: sends the torque command (joint N·m, bounded by ActuatorLimits, non-finite →
  /// zero) while enabled, zero torque and the start-up frames while starting. rt-safe.
  virtual void command_torque(double joint_torque_nm, std::int64_t now_ns) noexcept = 0;
  /// Offers one received frame. rt-safe.
  virtual FrameOwner handle_frame(const CanFrame& frame, std::int64_t now_ns) noexcept = 0;
  /// This tick's feedback in joint coordinates; resets `fresh` and the per-tick rejected count.
  /// rt-safe.
  virtual ActuatorFeedback feedback(std::int64_t now_ns) noexcept = 0;
  virtual const ActuatorStatus& status() const noexcept = 0;
  /// "AK80-9 motor 1 (ak_mit): no reply for 25.0 ms; last sent ...; last received ..." — which
  /// id, what was sent, what came back. Not rt-safe (builds a string).
  virtual std::string diagnostic() const = 0;
  virtual const char* protocol() const noexcept = 0;
  virtual std::uint32_t node_id() const noexcept = 0;
};

/// The common part of diagnostic(): state, counters, last frames (not rt-safe).
std::string describe_status(const ActuatorStatus& status, std::int64_t now_ns);

}  // namespace hesa::can

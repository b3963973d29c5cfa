// A CubeMars AK drive in MIT mode as an Actuator (pure torque: p = v = Kp = Kd = 0).
// Start-up: enter motor mode (FF…FC), enabled on the first valid reply. Every tick: one command
// frame, which the drive answers with one reply. The drive has no command watchdog of its own
// (REFERENCE.md §5): the host sends every tick and stops the drive itself (S15).
#pragma once

#include "drivers/can/actuator.hpp"
#include "drivers/can/actuator_bookkeeping.hpp"
#include "drivers/can/actuator_config.hpp"
#include "drivers/can/ak_mit_codec.hpp"
#include "drivers/can/bus.hpp"
#include "drivers/can/transmission.hpp"

namespace hesa::can {

class AkMitActuator final : public Actuator {
 public:
  AkMitActuator(CanBus& bus, const AkMitDriveConfig& drive, const AkModelRanges& ranges,
                const TransmissionConfig& transmission, const ActuatorLimits& limits);

  void enable(std::int64_t now_ns) noexcept override;
  void disable(std::int64_t now_ns) noexcept override;
  void command_torque(double joint_torque_nm, std::int64_t now_ns) noexcept override;
  FrameOwner handle_frame(const CanFrame& frame, std::int64_t now_ns) noexcept override;
  ActuatorFeedback feedback(std::int64_t now_ns) noexcept override;
  const ActuatorStatus& status() const noexcept override { return book_.status(); }
  std::string diagnostic() const override;
  const char* protocol() const noexcept override { return "ak_mit"; }
  std::uint32_t node_id() const noexcept override { return motor_id_; }

  /// Sets the drive's encoder zero (FF…FE); the drive goes silent for about a second. Only while
  /// disabled; returns false otherwise.
  bool set_zero(std::int64_t now_ns) noexcept;

 private:
  void check_timeout(std::int64_t now_ns) noexcept;

  AkMitDriveConfig drive_;
  AkMitRanges ranges_;
  Transmission transmission_;
  ActuatorLimits limits_;
  std::uint8_t motor_id_;
  AkReplyExpectation expect_;
  std::int64_t startup_timeout_ns_;
  std::int64_t feedback_timeout_ns_;
  std::int64_t start_ns_ = 0;
  ActuatorBookkeeping book_;
  MitReply reply_{};
  bool have_reply_ = false;
  bool fresh_ = false;
};

}  // namespace hesa::can

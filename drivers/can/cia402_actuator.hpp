// A CANopen CiA 402 drive in cyclic synchronous torque mode as an Actuator.
//
// Start-up (enable()): NMT pre-operational; SDO upload 0x6076 (rated torque); 0x6060 = 10 (CST);
// 0x6072 = safety torque limit in per-mille of rated; 0x1017 = heartbeat period; 0x1016:01 =
// consume the host's heartbeat (factor × period); map RPDO1 (0x6040 + 0x6071), TPDO1 (0x6041 +
// 0x6077), TPDO2 (0x6064 + 0x606C), all on every SYNC; read back 0x6061 == 10 and 0x6072; NMT
// start; then the controlword sequence [0x80] → 0x06 → 0x07 → 0x0F with target torque 0, one
// RPDO1 per tick, until the statusword shows operation enabled.
//
// Every tick: RPDO1 (controlword, target torque). SYNC and the host heartbeat come from the one
// CanopenMaster of the bus (a second SYNC per tick would double every TPDO).
#pragma once

#include <array>

#include "drivers/can/actuator.hpp"
#include "drivers/can/actuator_bookkeeping.hpp"
#include "drivers/can/actuator_config.hpp"
#include "drivers/can/bus.hpp"
#include "drivers/can/canopen.hpp"
#include "drivers/can/cia402.hpp"
#include "drivers/can/transmission.hpp"

namespace hesa::can {

/// SYNC every tick and the host's heartbeat every period (S15), once per bus.
class CanopenMaster {
 public:
  CanopenMaster(CanBus& bus, std::uint8_t host_node_id, std::int64_t heartbeat_period_ms) noexcept;
  /// After the tick's RPDOs: SYNC, and the heartbeat when its period has elapsed. rt-safe.
  void tick(std::int64_t now_ns) noexcept;
  std::uint64_t syncs_sent() const noexcept { return syncs_; }
  std::uint64_t heartbeats_sent() const noexcept { return heartbeats_; }

 private:
  CanBus& bus_;
  std::uint8_t host_node_id_;
  std::int64_t period_ns_;
  std::int64_t next_heartbeat_ns_ = 0;
  bool first_ = true;
  std::uint64_t syncs_ = 0;
  std::uint64_t heartbeats_ = 0;
};

class Cia402Actuator final : public Actuator {
 public:
  Cia402Actuator(CanBus& bus, const Cia402DriveConfig& drive,
                 const TransmissionConfig& transmission, const ActuatorLimits& limits);

  void enable(std::int64_t now_ns) noexcept override;
  void disable(std::int64_t now_ns) noexcept override;
  void command_torque(double joint_torque_nm, std::int64_t now_ns) noexcept override;
  FrameOwner handle_frame(const CanFrame& frame, std::int64_t now_ns) noexcept override;
  ActuatorFeedback feedback(std::int64_t now_ns) noexcept override;
  const ActuatorStatus& status() const noexcept override { return book_.status(); }
  std::string diagnostic() const override;
  const char* protocol() const noexcept override { return "cia402"; }
  std::uint32_t node_id() const noexcept override { return node_; }

  cia402::DriveState drive_state() const noexcept { return drive_state_; }
  canopen::NmtState nmt_state() const noexcept { return nmt_state_; }
  double rated_torque_nm() const noexcept { return rated_torque_nm_; }
  std::uint16_t max_torque_permille() const noexcept { return max_permille_; }

 private:
  enum class Phase : std::uint8_t { kIdle, kSdo, kEnabling, kRunning };
  static constexpr std::size_t kMaxSteps = 48;

  void send_step(std::int64_t now_ns) noexcept;
  void fail(ActuatorState state, const char* reason, std::int64_t now_ns) noexcept;
  void send_command(std::uint16_t controlword, std::int16_t torque_pm, std::int64_t now_ns) noexcept;
  FrameOwner on_sdo(const CanFrame& f, std::int64_t now_ns) noexcept;
  void check_timeouts(std::int64_t now_ns) noexcept;

  Cia402DriveConfig drive_;
  Transmission transmission_;
  ActuatorLimits limits_;
  std::uint8_t node_;
  std::int64_t sdo_timeout_ns_;
  std::int64_t startup_timeout_ns_;
  std::int64_t feedback_timeout_ns_;
  std::int64_t heartbeat_timeout_ns_;
  double rad_per_count_;

  Phase phase_ = Phase::kIdle;
  std::array<canopen::Sdo, kMaxSteps> steps_{};
  std::size_t step_count_ = 0;
  std::size_t step_ = 0;
  std::size_t max_torque_step_ = 0;
  std::size_t readback_max_torque_step_ = 0;
  std::int64_t step_sent_ns_ = 0;
  std::int64_t start_ns_ = 0;
  std::int64_t last_heartbeat_ns_ = -1;
  std::uint16_t previous_controlword_ = 0;
  double rated_torque_nm_ = 0.0;
  std::uint16_t max_permille_ = 0;

  cia402::DriveState drive_state_ = cia402::DriveState::kUnknown;
  canopen::NmtState nmt_state_ = canopen::NmtState::kBootUp;
  bool heard_heartbeat_ = false;
  cia402::StatusPdo status_pdo_{};
  cia402::MotionPdo motion_pdo_{};
  bool have_status_ = false;
  bool have_motion_ = false;
  bool fresh_status_ = false;
  bool fresh_motion_ = false;
  std::int64_t motion_rx_ns_ = 0;
  canopen::Emergency last_emcy_{};
  bool have_emcy_ = false;
  canopen::Sdo last_abort_{};
  bool have_abort_ = false;
  ActuatorBookkeeping book_;
};

}  // namespace hesa::can

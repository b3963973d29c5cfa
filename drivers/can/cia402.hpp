// CiA 402 drive profile (REFERENCE.md §6): the statusword/controlword state machine and the
// cyclic synchronous torque (CST) process data, as pure functions. No I/O, no Linux header.
#pragma once

#include <cstdint>
#include <string_view>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/canopen.hpp"
#include "drivers/can/reject.hpp"

namespace hesa::can::cia402 {

// Object dictionary indices used here.
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kMaxTorque = 0x6072;
inline constexpr std::uint16_t kRatedTorque = 0x6076;
inline constexpr std::uint16_t kTorqueActual = 0x6077;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kConsumerHeartbeat = 0x1016;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;
inline constexpr std::int8_t kModeCyclicSynchronousTorque = 10;

// Controlword commands.
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;  ///< also "disable operation"
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;  ///< acts on the rising edge of bit 7

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  ///< a statusword pattern the profile does not define
};
std::string_view drive_state_name(DriveState s) noexcept;

/// Statusword → state, with the masks of REFERENCE.md §6 (0x4F, then 0x6F). rt-safe.
DriveState decode_statusword(std::uint16_t statusword) noexcept;
/// A statusword that shows `state` (emulators, tests).
std::uint16_t encode_statusword(DriveState state) noexcept;

/// The controlword that moves a drive one step toward `operation enabled` from `state`
/// (REFERENCE.md: [fault → 0x80] → 0x06 → 0x07 → 0x0F). `previous` is the controlword sent last,
/// so that a fault reset gets its rising edge (0x00 between two 0x80). rt-safe.
std::uint16_t enable_step(DriveState state, std::uint16_t previous) noexcept;

/// The drive-side transition for a controlword (emulators): the state after the command.
DriveState apply_controlword(DriveState state, std::uint16_t controlword,
                             std::uint16_t previous_controlword, bool fault_present) noexcept;

// ---- CST process data (the mapping this project configures) -----------------------------------
/// RPDO1 = 0x6040 controlword (16) + 0x6071 target torque (16), 4 bytes.
/// TPDO1 = 0x6041 statusword (16) + 0x6077 actual torque (16), 4 bytes.
/// TPDO2 = 0x6064 position (32) + 0x606C velocity (32), 8 bytes.
canopen::PdoMapping rpdo1_mapping() noexcept;
canopen::PdoMapping tpdo1_mapping() noexcept;
canopen::PdoMapping tpdo2_mapping() noexcept;

struct CommandPdo {
  std::uint16_t controlword = 0;
  std::int16_t target_torque_permille = 0;  ///< of rated torque 0x6076
};
struct StatusPdo {
  std::uint16_t statusword = 0;
  std::int16_t torque_actual_permille = 0;
};
struct MotionPdo {
  std::int32_t position_counts = 0;
  std::int32_t velocity_counts_s = 0;
};

CanFrame encode_command_pdo(std::uint8_t node, const CommandPdo& pdo) noexcept;
Reject decode_command_pdo(const CanFrame& frame, std::uint8_t node, CommandPdo& out) noexcept;
CanFrame encode_status_pdo(std::uint8_t node, const StatusPdo& pdo) noexcept;
Reject decode_status_pdo(const CanFrame& frame, std::uint8_t node, StatusPdo& out) noexcept;
CanFrame encode_motion_pdo(std::uint8_t node, const MotionPdo& pdo) noexcept;
Reject decode_motion_pdo(const CanFrame& frame, std::uint8_t node, MotionPdo& out) noexcept;

/// Torque (motor side, N·m) → per-mille of rated torque, clamped to ±max_permille (0x6072);
/// a non-finite torque gives 0 (S3). `clamped` tells whether the value was limited. rt-safe.
std::int16_t torque_to_permille(double torque_nm, double rated_torque_nm,
                                std::uint16_t max_permille, bool* clamped = nullptr) noexcept;
double permille_to_torque(std::int16_t permille, double rated_torque_nm) noexcept;
/// The 0x6072 value for a torque limit: floor(limit / rated · 1000), at most 0x7FFF.
std::uint16_t max_torque_permille(double limit_nm, double rated_torque_nm) noexcept;

}  // namespace hesa::can::cia402

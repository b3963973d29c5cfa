#include "drivers/can/cia402.hpp"

#include <cmath>

namespace hesa::can::cia402 {

std::string_view drive_state_name(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return "not ready to switch on";
    case DriveState::kSwitchOnDisabled: return "switch on disabled";
    case DriveState::kReadyToSwitchOn: return "ready to switch on";
    case DriveState::kSwitchedOn: return "switched on";
    case DriveState::kOperationEnabled: return "operation enabled";
    case DriveState::kQuickStopActive: return "quick stop active";
    case DriveState::kFaultReactionActive: return "fault reaction active";
    case DriveState::kFault: return "fault";
    case DriveState::kUnknown: return "unknown statusword";
  }
  return "?";
}

DriveState decode_statusword(std::uint16_t sw) noexcept {
  switch (sw & 0x4Fu) {
    case 0x00: return DriveState::kNotReadyToSwitchOn;
    case 0x40: return DriveState::kSwitchOnDisabled;
    case 0x0F: return DriveState::kFaultReactionActive;
    case 0x08: return DriveState::kFault;
    default: break;
  }
  switch (sw & 0x6Fu) {
    case 0x21: return DriveState::kReadyToSwitchOn;
    case 0x23: return DriveState::kSwitchedOn;
    case 0x27: return DriveState::kOperationEnabled;
    case 0x07: return DriveState::kQuickStopActive;
    default: return DriveState::kUnknown;
  }
}

std::uint16_t encode_statusword(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return 0x0000;
    case DriveState::kSwitchOnDisabled: return 0x0040;
    case DriveState::kReadyToSwitchOn: return 0x0021;
    case DriveState::kSwitchedOn: return 0x0023;
    case DriveState::kOperationEnabled: return 0x0027;
    case DriveState::kQuickStopActive: return 0x0007;
    case DriveState::kFaultReactionActive: return 0x000F;
    case DriveState::kFault: return 0x0008;
    case DriveState::kUnknown: return 0x0001;
  }
  return 0x0001;
}

std::uint16_t enable_step(DriveState state, std::uint16_t previous) noexcept {
  switch (state) {
    case DriveState::kFault:
      // Fault reset acts on a rising edge of bit 7: drop it for one step if it was already set.
      return (previous & kCwFaultReset) != 0 ? kCwDisableVoltage : kCwFaultReset;
    case DriveState::kSwitchOnDisabled: return kCwShutdown;
    case DriveState::kReadyToSwitchOn: return kCwSwitchOn;
    case DriveState::kSwitchedOn: return kCwEnableOperation;
    case DriveState::kOperationEnabled: return kCwEnableOperation;
    case DriveState::kQuickStopActive: return kCwDisableVoltage;
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kFaultReactionActive:
    case DriveState::kUnknown: return kCwDisableVoltage;
  }
  return kCwDisableVoltage;
}

namespace {
enum class Cmd { kNone, kShutdown, kSwitchOn, kEnable, kDisableVoltage, kQuickStop };
Cmd command_of(std::uint16_t cw) {
  if ((cw & 0x82u) == 0x00u) return Cmd::kDisableVoltage;
  if ((cw & 0x86u) == 0x02u) return Cmd::kQuickStop;
  if ((cw & 0x87u) == 0x06u) return Cmd::kShutdown;
  if ((cw & 0x8Fu) == 0x07u) return Cmd::kSwitchOn;
  if ((cw & 0x8Fu) == 0x0Fu) return Cmd::kEnable;
  return Cmd::kNone;
}
}  // namespace

DriveState apply_controlword(DriveState s, std::uint16_t cw, std::uint16_t prev,
                             bool fault_present) noexcept {
  if (s == DriveState::kFault) {
    const bool rising = (cw & kCwFaultReset) != 0 && (prev & kCwFaultReset) == 0;
    return rising && !fault_present ? DriveState::kSwitchOnDisabled : DriveState::kFault;
  }
  if (s == DriveState::kFaultReactionActive || s == DriveState::kNotReadyToSwitchOn) return s;
  const Cmd c = command_of(cw);
  switch (s) {
    case DriveState::kSwitchOnDisabled:
      return c == Cmd::kShutdown ? DriveState::kReadyToSwitchOn : s;
    case DriveState::kReadyToSwitchOn:
      if (c == Cmd::kSwitchOn) return DriveState::kSwitchedOn;
      if (c == Cmd::kEnable) return DriveState::kOperationEnabled;
      if (c == Cmd::kDisableVoltage || c == Cmd::kQuickStop) return DriveState::kSwitchOnDisabled;
      return s;
    case DriveState::kSwitchedOn:
      if (c == Cmd::kEnable) return DriveState::kOperationEnabled;
      if (c == Cmd::kShutdown) return DriveState::kReadyToSwitchOn;
      if (c == Cmd::kDisableVoltage || c == Cmd::kQuickStop) return DriveState::kSwitchOnDisabled;
      return s;
    case DriveState::kOperationEnabled:
      if (c == Cmd::kSwitchOn) return DriveState::kSwitchedOn;
      if (c == Cmd::kShutdown) return DriveState::kReadyToSwitchOn;
      if (c == Cmd::kDisableVoltage) return DriveState::kSwitchOnDisabled;
      if (c == Cmd::kQuickStop) return DriveState::kQuickStopActive;
      return s;
    case DriveState::kQuickStopActive:
      if (c == Cmd::kDisableVoltage) return DriveState::kSwitchOnDisabled;
      if (c == Cmd::kEnable) return DriveState::kOperationEnabled;
      return s;
    default: return s;
  }
}

canopen::PdoMapping rpdo1_mapping() noexcept {
  canopen::PdoMapping m;
  m.transmit = false;
  m.number = 0;
  m.transmission_type = 1;
  m.entries[0] = {kControlword, 0, 16};
  m.entries[1] = {kTargetTorque, 0, 16};
  m.entry_count = 2;
  return m;
}
canopen::PdoMapping tpdo1_mapping() noexcept {
  canopen::PdoMapping m;
  m.transmit = true;
  m.number = 0;
  m.transmission_type = 1;
  m.entries[0] = {kStatusword, 0, 16};
  m.entries[1] = {kTorqueActual, 0, 16};
  m.entry_count = 2;
  return m;
}
canopen::PdoMapping tpdo2_mapping() noexcept {
  canopen::PdoMapping m;
  m.transmit = true;
  m.number = 1;
  m.transmission_type = 1;
  m.entries[0] = {kPositionActual, 0, 32};
  m.entries[1] = {kVelocityActual, 0, 32};
  m.entry_count = 2;
  return m;
}

namespace {
std::uint8_t u8(std::uint32_t v) { return static_cast<std::uint8_t>(v & 0xFFu); }
bool plain_data(const CanFrame& f) { return !f.remote && !f.error && !f.extended; }
std::uint16_t le16(const CanFrame& f, std::size_t at) {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}
std::uint32_t le32(const CanFrame& f, std::size_t at) {
  return std::uint32_t{f.data[at]} | (std::uint32_t{f.data[at + 1]} << 8) |
         (std::uint32_t{f.data[at + 2]} << 16) | (std::uint32_t{f.data[at + 3]} << 24);
}
Reject check(const CanFrame& f, std::uint32_t id, std::uint8_t length) {
  if (!plain_data(f)) return Reject::kBadFlags;
  if (f.id != id) return Reject::kUnknownId;
  if (f.length != length) return Reject::kWrongLength;
  return Reject::kNone;
}
}  // namespace

CanFrame encode_command_pdo(std::uint8_t node, const CommandPdo& p) noexcept {
  const auto t = static_cast<std::uint16_t>(p.target_torque_permille);
  return CanFrame::make(canopen::rpdo_id(0, node),
                        {u8(p.controlword), u8(p.controlword >> 8u), u8(t), u8(t >> 8u)});
}
Reject decode_command_pdo(const CanFrame& f, std::uint8_t node, CommandPdo& out) noexcept {
  const Reject r = check(f, canopen::rpdo_id(0, node), 4);
  if (r != Reject::kNone) return r;
  out.controlword = le16(f, 0);
  out.target_torque_permille = static_cast<std::int16_t>(le16(f, 2));
  return Reject::kNone;
}
CanFrame encode_status_pdo(std::uint8_t node, const StatusPdo& p) noexcept {
  const auto t = static_cast<std::uint16_t>(p.torque_actual_permille);
  return CanFrame::make(canopen::tpdo_id(0, node),
                        {u8(p.statusword), u8(p.statusword >> 8u), u8(t), u8(t >> 8u)});
}
Reject decode_status_pdo(const CanFrame& f, std::uint8_t node, StatusPdo& out) noexcept {
  const Reject r = check(f, canopen::tpdo_id(0, node), 4);
  if (r != Reject::kNone) return r;
  out.statusword = le16(f, 0);
  out.torque_actual_permille = static_cast<std::int16_t>(le16(f, 2));
  return Reject::kNone;
}
CanFrame encode_motion_pdo(std::uint8_t node, const MotionPdo& p) noexcept {
  const auto a = static_cast<std::uint32_t>(p.position_counts);
  const auto b = static_cast<std::uint32_t>(p.velocity_counts_s);
  return CanFrame::make(canopen::tpdo_id(1, node), {u8(a), u8(a >> 8u), u8(a >> 16u), u8(a >> 24u),
                                                    u8(b), u8(b >> 8u), u8(b >> 16u), u8(b >> 24u)});
}
Reject decode_motion_pdo(const CanFrame& f, std::uint8_t node, MotionPdo& out) noexcept {
  const Reject r = check(f, canopen::tpdo_id(1, node), 8);
  if (r != Reject::kNone) return r;
  out.position_counts = static_cast<std::int32_t>(le32(f, 0));
  out.velocity_counts_s = static_cast<std::int32_t>(le32(f, 4));
  return Reject::kNone;
}

std::int16_t torque_to_permille(double torque_nm, double rated_nm, std::uint16_t max_permille,
                                bool* clamped) noexcept {
  if (clamped != nullptr) *clamped = false;
  if (!std::isfinite(torque_nm) || !(rated_nm > 0.0)) {
    if (clamped != nullptr) *clamped = !std::isfinite(torque_nm);
    return 0;
  }
  const double limit = max_permille > 0x7FFF ? 32767.0 : static_cast<double>(max_permille);
  double pm = std::round(torque_nm / rated_nm * 1000.0);
  if (pm > limit) {
    pm = limit;
    if (clamped != nullptr) *clamped = true;
  } else if (pm < -limit) {
    pm = -limit;
    if (clamped != nullptr) *clamped = true;
  }
  return static_cast<std::int16_t>(pm);
}

double permille_to_torque(std::int16_t permille, double rated_nm) noexcept {
  return static_cast<double>(permille) * rated_nm / 1000.0;
}

std::uint16_t max_torque_permille(double limit_nm, double rated_nm) noexcept {
  if (!std::isfinite(limit_nm) || !(limit_nm > 0.0) || !(rated_nm > 0.0)) return 0;
  const double pm = std::floor(limit_nm / rated_nm * 1000.0);
  return pm >= 32767.0 ? std::uint16_t{0x7FFF} : static_cast<std::uint16_t>(pm);
}

}  // namespace hesa::can::cia402

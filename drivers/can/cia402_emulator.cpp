#include "drivers/can/cia402_emulator.hpp"

#include <cmath>

#include "common/units.hpp"

namespace hesa::can {

namespace co = canopen;
namespace ds = cia402;

Cia402Emulator::Cia402Emulator(CanBus& bus, const Cia402EmulatorConfig& config) noexcept
    : bus_(bus), config_(config) {
  // Factory default mapping: everything invalid until the host maps it.
}

void Cia402Emulator::send(const CanFrame& f) noexcept {
  if (!silent_) (void)bus_.send(f);
}

void Cia402Emulator::emcy(std::uint16_t code) noexcept {
  co::Emergency e;
  e.error_code = code;
  e.error_register = error_register_;
  send(co::encode_emcy(config_.node_id, e));
}

void Cia402Emulator::inject_fault(std::uint16_t code) noexcept {
  fault_present_ = true;
  error_register_ |= 0x01;
  emcy(code);
  state_ = ds::DriveState::kFaultReactionActive;
}

void Cia402Emulator::set_motion(double position_rad, double velocity_rad_s) noexcept {
  position_rad_ = position_rad;
  velocity_rad_s_ = velocity_rad_s;
}

double Cia402Emulator::applied_torque_nm() const noexcept {
  if (state_ != ds::DriveState::kOperationEnabled || mode_ != ds::kModeCyclicSynchronousTorque) {
    return 0.0;
  }
  const int limit = max_torque_pm_ > 0x7FFF ? 0x7FFF : max_torque_pm_;
  int pm = target_pm_;
  if (pm > limit) pm = limit;
  if (pm < -limit) pm = -limit;
  return pm * config_.rated_torque_nm / 1000.0;
}

void Cia402Emulator::step(std::int64_t now_ns) noexcept {
  CanFrame f;
  while (bus_.receive(f, 0)) handle(f, now_ns);
  advance(now_ns);
}

void Cia402Emulator::advance(std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  if (state_ == ds::DriveState::kFaultReactionActive) state_ = ds::DriveState::kFault;
  if (!boot_sent_) {
    send(co::encode_heartbeat(config_.node_id, co::NmtState::kBootUp));
    boot_sent_ = true;
    next_heartbeat_ns_ = now_ns;
  }
  if (heartbeat_on_ && heartbeat_ms_ > 0 && now_ns >= next_heartbeat_ns_) {
    send(co::encode_heartbeat(config_.node_id, nmt_));
    next_heartbeat_ns_ = now_ns + std::int64_t{heartbeat_ms_} * 1'000'000;
  }
  // Heartbeat consumer: the host's heartbeat missing → EMCY 0x8130 and a fault (S15).
  const std::uint32_t consumer_ms = consumer_ & 0xFFFFu;
  if (consumer_ms > 0 && last_host_heartbeat_ns_ >= 0 && !fault_present_ &&
      now_ns - last_host_heartbeat_ns_ > std::int64_t{consumer_ms} * 1'000'000) {
    inject_fault(0x8130);
    consumer_fault_ = true;
  }
}

bool Cia402Emulator::handle(const CanFrame& f, std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  if (f.extended || f.remote || f.error) return false;
  const std::uint8_t node = config_.node_id;
  if (f.id == co::kNmtId) {
    co::NmtCommand c{};
    std::uint8_t target = 0;
    if (co::decode_nmt(f, c, target) != Reject::kNone) return false;
    if (target != 0 && target != node) return false;
    switch (c) {
      case co::NmtCommand::kStart: nmt_ = co::NmtState::kOperational; break;
      case co::NmtCommand::kStop: nmt_ = co::NmtState::kStopped; break;
      case co::NmtCommand::kEnterPreOperational: nmt_ = co::NmtState::kPreOperational; break;
      case co::NmtCommand::kResetNode:
      case co::NmtCommand::kResetCommunication:
        nmt_ = co::NmtState::kPreOperational;
        boot_sent_ = false;
        break;
    }
    return true;
  }
  if (f.id == co::kSyncId) {
    ++syncs_;
    on_sync();
    return true;
  }
  if (f.id == co::sdo_request_id(node)) {
    co::Sdo s;
    if (co::decode_sdo_request(f, node, s) == Reject::kNone) {
      on_sdo(s);
    } else if (f.length == 8) {
      send(co::encode_sdo_response(node, {co::SdoKind::kAbort,
                                          static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8)),
                                          f.data[3], 0, co::kAbortUnknownCommand}));
    }
    return true;
  }
  const std::uint32_t consumer_node = (consumer_ >> 16) & 0x7Fu;
  if (consumer_node != 0 && f.id == co::heartbeat_id(static_cast<std::uint8_t>(consumer_node))) {
    last_host_heartbeat_ns_ = now_ns;
    if (consumer_fault_) {  // the cause is gone; the fault itself still needs a reset
      consumer_fault_ = false;
      fault_present_ = false;
    }
    return true;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const Pdo& p = rpdo_[k];
    if ((p.cob_id & 0x80000000u) != 0 || f.id != (p.cob_id & 0x7FFu)) continue;
    if (nmt_ != co::NmtState::kOperational) return true;
    // Unpack by the mapping.
    std::size_t bit = 0;
    for (std::size_t i = 0; i < p.count; ++i) {
      const auto index = static_cast<std::uint16_t>(p.entries[i] >> 16);
      const auto bits = static_cast<std::uint8_t>(p.entries[i] & 0xFFu);
      std::uint32_t v = 0;
      for (std::size_t b = 0; b < bits / 8u; ++b) v |= std::uint32_t{f.data[bit / 8 + b]} << (8 * b);
      bit += bits;
      if (bit > 8u * f.length) return true;  // short frame: ignore
      std::uint32_t abort = 0;
      write_object(index, static_cast<std::uint8_t>((p.entries[i] >> 8) & 0xFFu), v, abort);
    }
    return true;
  }
  return false;
}

void Cia402Emulator::set_controlword(std::uint16_t cw) noexcept {
  state_ = ds::apply_controlword(state_, cw, controlword_, fault_present_);
  if (state_ == ds::DriveState::kSwitchOnDisabled) error_register_ = 0;
  controlword_ = cw;
}

void Cia402Emulator::on_sync() noexcept {
  if (nmt_ != co::NmtState::kOperational) return;
  for (std::size_t k = 0; k < 4; ++k) {
    const Pdo& p = tpdo_[k];
    if ((p.cob_id & 0x80000000u) != 0 || p.type < 1 || p.type > 240) continue;
    if (syncs_ % p.type != 0) continue;
    CanFrame f;
    f.id = p.cob_id & 0x7FFu;
    std::size_t byte = 0;
    for (std::size_t i = 0; i < p.count; ++i) {
      std::uint32_t v = 0;
      std::uint8_t size = 0;
      std::uint32_t abort = 0;
      read_object(static_cast<std::uint16_t>(p.entries[i] >> 16),
                  static_cast<std::uint8_t>((p.entries[i] >> 8) & 0xFFu), v, size, abort);
      const std::size_t n = (p.entries[i] & 0xFFu) / 8u;
      for (std::size_t b = 0; b < n && byte < 8; ++b) f.data[byte++] = static_cast<std::uint8_t>(v >> (8 * b));
    }
    f.length = static_cast<std::uint8_t>(byte);
    send(f);
  }
}

bool Cia402Emulator::read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& v,
                                 std::uint8_t& size, std::uint32_t& abort) const noexcept {
  const double counts_per_rad = config_.position_counts_per_rev / (2.0 * kPi);
  size = 4;
  switch (index) {
    case 0x1001: v = error_register_; size = 1; return true;
    case ds::kConsumerHeartbeat:
      if (sub == 0) { v = 1; size = 1; return true; }
      if (sub == 1) { v = consumer_; return true; }
      abort = co::kAbortNoSubindex;
      return false;
    case ds::kProducerHeartbeat: v = heartbeat_ms_; size = 2; return true;
    case ds::kControlword: v = controlword_; size = 2; return true;
    case ds::kStatusword: v = ds::encode_statusword(state_) | 0x0200u; size = 2; return true;
    case ds::kModesOfOperation:
    case ds::kModesOfOperationDisplay:
      v = static_cast<std::uint8_t>(mode_);
      size = 1;
      return true;
    case ds::kPositionActual:
      v = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(position_rad_ * counts_per_rad)));
      return true;
    case ds::kVelocityActual:
      v = static_cast<std::uint32_t>(
          static_cast<std::int32_t>(std::lround(velocity_rad_s_ * counts_per_rad)));
      return true;
    case ds::kTargetTorque: v = static_cast<std::uint16_t>(target_pm_); size = 2; return true;
    case ds::kMaxTorque: v = max_torque_pm_; size = 2; return true;
    case ds::kRatedTorque:
      v = static_cast<std::uint32_t>(std::lround(config_.rated_torque_nm * 1000.0));
      return true;
    case ds::kTorqueActual: {
      const double pm = applied_torque_nm() / config_.rated_torque_nm * 1000.0;
      v = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(pm)));
      size = 2;
      return true;
    }
    default: break;
  }
  const bool is_comm = (index >= 0x1400 && index <= 0x1403) || (index >= 0x1800 && index <= 0x1803);
  const bool is_map = (index >= 0x1600 && index <= 0x1603) || (index >= 0x1A00 && index <= 0x1A03);
  if (is_comm || is_map) {
    const bool tx = index >= 0x1800;
    const Pdo& p = (tx ? tpdo_ : rpdo_)[index & 0x3u];
    if (is_comm) {
      if (sub == 1) { v = p.cob_id; return true; }
      if (sub == 2) { v = p.type; size = 1; return true; }
    } else {
      if (sub == 0) { v = p.count; size = 1; return true; }
      if (sub >= 1 && sub <= co::kMaxPdoEntries) { v = p.entries[sub - 1]; return true; }
    }
    abort = co::kAbortNoSubindex;
    return false;
  }
  abort = co::kAbortNoObject;
  return false;
}

bool Cia402Emulator::write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t v,
                                  std::uint32_t& abort) noexcept {
  switch (index) {
    case ds::kControlword: set_controlword(static_cast<std::uint16_t>(v)); return true;
    case ds::kTargetTorque: target_pm_ = static_cast<std::int16_t>(v & 0xFFFFu); return true;
    case ds::kModesOfOperation:
      if (static_cast<std::int8_t>(v & 0xFFu) != ds::kModeCyclicSynchronousTorque || !config_.accept_cst) {
        abort = co::kAbortValueRange;
        return false;
      }
      mode_ = static_cast<std::int8_t>(v & 0xFFu);
      return true;
    case ds::kMaxTorque: max_torque_pm_ = static_cast<std::uint16_t>(v); return true;
    case ds::kProducerHeartbeat:
      heartbeat_ms_ = static_cast<std::uint16_t>(v);
      next_heartbeat_ns_ = now_ns_;
      return true;
    case ds::kConsumerHeartbeat:
      if (sub != 1) { abort = co::kAbortNoSubindex; return false; }
      consumer_ = v;
      last_host_heartbeat_ns_ = now_ns_;
      return true;
    case ds::kStatusword: case ds::kModesOfOperationDisplay: case ds::kPositionActual:
    case ds::kVelocityActual: case ds::kRatedTorque: case ds::kTorqueActual: case 0x1001:
      abort = co::kAbortReadOnly;
      return false;
    default: break;
  }
  const bool is_comm = (index >= 0x1400 && index <= 0x1403) || (index >= 0x1800 && index <= 0x1803);
  const bool is_map = (index >= 0x1600 && index <= 0x1603) || (index >= 0x1A00 && index <= 0x1A03);
  if (!is_comm && !is_map) {
    abort = co::kAbortNoObject;
    return false;
  }
  if (nmt_ == co::NmtState::kOperational) {
    abort = co::kAbortDeviceState;
    return false;
  }
  const bool tx = index >= 0x1800;
  Pdo& p = (tx ? tpdo_ : rpdo_)[index & 0x3u];
  if (is_comm) {
    if (sub == 1) { p.cob_id = v; return true; }
    if (sub == 2) { p.type = static_cast<std::uint8_t>(v); return true; }
    abort = co::kAbortNoSubindex;
    return false;
  }
  if ((p.cob_id & 0x80000000u) == 0) {  // mapping changes need the PDO invalid
    abort = co::kAbortDeviceState;
    return false;
  }
  if (sub == 0) {
    std::size_t bits = 0;
    for (std::size_t i = 0; i < v && i < co::kMaxPdoEntries; ++i) bits += p.entries[i] & 0xFFu;
    if (v > co::kMaxPdoEntries || bits > 64) {
      abort = 0x06040042;
      return false;
    }
    p.count = static_cast<std::uint8_t>(v);
    return true;
  }
  if (sub > co::kMaxPdoEntries || p.count != 0) {
    abort = sub > co::kMaxPdoEntries ? co::kAbortNoSubindex : co::kAbortDeviceState;
    return false;
  }
  const auto obj = static_cast<std::uint16_t>(v >> 16);
  const bool mappable = tx ? (obj == ds::kStatusword || obj == ds::kTorqueActual ||
                              obj == ds::kPositionActual || obj == ds::kVelocityActual ||
                              obj == ds::kModesOfOperationDisplay)
                           : (obj == ds::kControlword || obj == ds::kTargetTorque);
  if (!mappable) {
    abort = co::kAbortCannotMap;
    return false;
  }
  p.entries[sub - 1] = v;
  return true;
}

void Cia402Emulator::on_sdo(const co::Sdo& s) noexcept {
  const std::uint8_t node = config_.node_id;
  co::Sdo r;
  r.index = s.index;
  r.subindex = s.subindex;
  std::uint32_t abort = 0;
  if (refused_code_ != 0 && s.index == refused_index_) {
    abort = refused_code_;
  } else if (s.kind == co::SdoKind::kUploadRequest) {
    std::uint32_t v = 0;
    std::uint8_t size = 0;
    if (read_object(s.index, s.subindex, v, size, abort)) {
      r.kind = co::SdoKind::kUploadResponse;
      r.size = size;
      r.value = v;
      send(co::encode_sdo_response(node, r));
      return;
    }
  } else if (s.kind == co::SdoKind::kDownloadRequest) {
    if (write_object(s.index, s.subindex, s.value, abort)) {
      r.kind = co::SdoKind::kDownloadResponse;
      send(co::encode_sdo_response(node, r));
      return;
    }
  } else {
    abort = co::kAbortUnknownCommand;
  }
  r.kind = co::SdoKind::kAbort;
  r.value = abort == 0 ? co::kAbortGeneral : abort;
  send(co::encode_sdo_response(node, r));
}

}  // namespace hesa::can

#include "drivers/can/canopen.hpp"

namespace hesa::can::canopen {

namespace {
std::uint8_t u8(std::uint32_t v) { return static_cast<std::uint8_t>(v & 0xFFu); }
bool plain_data(const CanFrame& f) { return !f.remote && !f.error && !f.extended; }
std::uint32_t le32(const std::array<std::uint8_t, kMaxDataBytes>& d, std::size_t at) {
  return std::uint32_t{d[at]} | (std::uint32_t{d[at + 1]} << 8) |
         (std::uint32_t{d[at + 2]} << 16) | (std::uint32_t{d[at + 3]} << 24);
}
void put_le32(std::array<std::uint8_t, kMaxDataBytes>& d, std::size_t at, std::uint32_t v) {
  d[at] = u8(v);
  d[at + 1] = u8(v >> 8);
  d[at + 2] = u8(v >> 16);
  d[at + 3] = u8(v >> 24);
}
std::uint8_t clamp_size(std::uint8_t size) { return size >= 1 && size <= 4 ? size : 4; }
std::uint32_t size_mask(std::uint8_t size) {
  return size >= 4 ? 0xFFFFFFFFu : ((1u << (8u * size)) - 1u);
}
}  // namespace

CanFrame encode_nmt(NmtCommand command, std::uint8_t node) noexcept {
  return CanFrame::make(kNmtId, {static_cast<std::uint8_t>(command), node});
}

Reject decode_nmt(const CanFrame& f, NmtCommand& command, std::uint8_t& node) noexcept {
  if (!plain_data(f)) return Reject::kBadFlags;
  if (f.id != kNmtId) return Reject::kUnknownId;
  if (f.length != 2) return Reject::kWrongLength;
  switch (f.data[0]) {
    case 0x01: case 0x02: case 0x80: case 0x81: case 0x82: break;
    default: return Reject::kOutOfRange;
  }
  if (f.data[1] > 127) return Reject::kOutOfRange;
  command = static_cast<NmtCommand>(f.data[0]);
  node = f.data[1];
  return Reject::kNone;
}

CanFrame encode_sync() noexcept {
  CanFrame f;
  f.id = kSyncId;
  return f;
}

std::string_view nmt_state_name(NmtState s) noexcept {
  switch (s) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre-operational";
  }
  return "?";
}

CanFrame encode_heartbeat(std::uint8_t node, NmtState state) noexcept {
  return CanFrame::make(heartbeat_id(node), {static_cast<std::uint8_t>(state)});
}

Reject decode_heartbeat(const CanFrame& f, std::uint8_t node, NmtState& state) noexcept {
  if (!plain_data(f)) return Reject::kBadFlags;
  if (f.id != heartbeat_id(node)) return Reject::kUnknownId;
  if (f.length != 1) return Reject::kWrongLength;
  const std::uint8_t s = f.data[0] & 0x7Fu;
  switch (s) {
    case 0x00: case 0x04: case 0x05: case 0x7F: break;
    default: return Reject::kOutOfRange;
  }
  state = static_cast<NmtState>(s);
  return Reject::kNone;
}

CanFrame encode_emcy(std::uint8_t node, const Emergency& e) noexcept {
  CanFrame f;
  f.id = emcy_id(node);
  f.length = 8;
  f.data = {u8(e.error_code), u8(e.error_code >> 8u), e.error_register, e.manufacturer[0],
            e.manufacturer[1], e.manufacturer[2], e.manufacturer[3], e.manufacturer[4]};
  return f;
}

Reject decode_emcy(const CanFrame& f, std::uint8_t node, Emergency& out) noexcept {
  if (!plain_data(f)) return Reject::kBadFlags;
  if (f.id != emcy_id(node)) return Reject::kUnknownId;
  if (f.length != 8) return Reject::kWrongLength;
  out.error_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  out.error_register = f.data[2];
  for (std::size_t i = 0; i < 5; ++i) out.manufacturer[i] = f.data[3 + i];
  return Reject::kNone;
}

std::string_view emcy_class_name(std::uint16_t code) noexcept {
  if (code == 0x0000) return "error reset / no error";
  if ((code >> 8) == 0xFF) return "device specific";
  switch (code >> 12) {
    case 0x1: return "generic error";
    case 0x2: return "current";
    case 0x3: return "voltage";
    case 0x4: return "temperature";
    case 0x5: return "device hardware";
    case 0x6: return "device software";
    case 0x7: return "additional modules";
    case 0x8: return "monitoring / communication";
    case 0x9: return "external error";
    case 0xF: return "additional functions";
    default: return "unknown class";
  }
}

// ---- SDO ---------------------------------------------------------------------------------------
namespace {
CanFrame encode_sdo(std::uint32_t id, const Sdo& s, bool request) {
  CanFrame f;
  f.id = id;
  f.length = 8;
  std::uint8_t cmd = 0;
  std::uint32_t value = s.value;
  switch (s.kind) {
    case SdoKind::kDownloadRequest: {
      const std::uint8_t n = clamp_size(s.size);
      cmd = static_cast<std::uint8_t>(0x23u | ((4u - n) << 2));
      value &= size_mask(n);
      break;
    }
    case SdoKind::kDownloadResponse: cmd = 0x60; value = 0; break;
    case SdoKind::kUploadRequest: cmd = 0x40; value = 0; break;
    case SdoKind::kUploadResponse: {
      const std::uint8_t n = clamp_size(s.size);
      cmd = static_cast<std::uint8_t>(0x43u | ((4u - n) << 2));
      value &= size_mask(n);
      break;
    }
    case SdoKind::kAbort: cmd = 0x80; break;
  }
  (void)request;
  f.data[0] = cmd;
  f.data[1] = u8(s.index);
  f.data[2] = u8(s.index >> 8u);
  f.data[3] = s.subindex;
  put_le32(f.data, 4, value);
  return f;
}

Reject decode_sdo(const CanFrame& f, std::uint32_t id, bool request, Sdo& out) {
  if (!plain_data(f)) return Reject::kBadFlags;
  if (f.id != id) return Reject::kUnknownId;
  if (f.length != 8) return Reject::kWrongLength;
  const std::uint8_t cmd = f.data[0];
  Sdo s;
  s.index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  s.subindex = f.data[3];
  s.value = le32(f.data, 4);
  if (cmd == 0x80) {
    s.kind = SdoKind::kAbort;
  } else if (request && (cmd & 0xE3u) == 0x23u) {  // ccs=1, expedited, size indicated
    s.kind = SdoKind::kDownloadRequest;
    s.size = static_cast<std::uint8_t>(4u - ((cmd >> 2) & 0x3u));
    s.value &= size_mask(s.size);
  } else if (request && cmd == 0x40) {
    s.kind = SdoKind::kUploadRequest;
    s.value = 0;
  } else if (!request && cmd == 0x60) {
    s.kind = SdoKind::kDownloadResponse;
    s.value = 0;
  } else if (!request && (cmd & 0xE3u) == 0x43u) {  // scs=2, expedited, size indicated
    s.kind = SdoKind::kUploadResponse;
    s.size = static_cast<std::uint8_t>(4u - ((cmd >> 2) & 0x3u));
    s.value &= size_mask(s.size);
  } else {
    return Reject::kOutOfRange;  // segmented, block, or malformed command specifier
  }
  out = s;
  return Reject::kNone;
}
}  // namespace

CanFrame encode_sdo_request(std::uint8_t node, const Sdo& sdo) noexcept {
  return encode_sdo(sdo_request_id(node), sdo, true);
}
CanFrame encode_sdo_response(std::uint8_t node, const Sdo& sdo) noexcept {
  return encode_sdo(sdo_response_id(node), sdo, false);
}
Reject decode_sdo_request(const CanFrame& f, std::uint8_t node, Sdo& out) noexcept {
  return decode_sdo(f, sdo_request_id(node), true, out);
}
Reject decode_sdo_response(const CanFrame& f, std::uint8_t node, Sdo& out) noexcept {
  return decode_sdo(f, sdo_response_id(node), false, out);
}

std::string_view sdo_abort_text(std::uint32_t code) noexcept {
  switch (code) {
    case 0x05030000: return "toggle bit not alternated";
    case kAbortTimeout: return "SDO protocol timed out";
    case kAbortUnknownCommand: return "client/server command specifier not valid or unknown";
    case 0x05040005: return "out of memory";
    case 0x06010000: return "unsupported access to an object";
    case kAbortWriteOnly: return "attempt to read a write only object";
    case kAbortReadOnly: return "attempt to write a read only object";
    case kAbortNoObject: return "object does not exist in the object dictionary";
    case kAbortCannotMap: return "object cannot be mapped to the PDO";
    case 0x06040042: return "number and length of objects to be mapped would exceed PDO length";
    case 0x06040043: return "general parameter incompatibility";
    case 0x06060000: return "access failed due to a hardware error";
    case kAbortLengthMismatch: return "data type does not match, length of service parameter does not match";
    case 0x06070012: return "data type does not match, length too high";
    case 0x06070013: return "data type does not match, length too low";
    case kAbortNoSubindex: return "sub-index does not exist";
    case kAbortValueRange: return "invalid value for parameter";
    case kAbortValueTooHigh: return "value of parameter written too high";
    case 0x06090032: return "value of parameter written too low";
    case kAbortGeneral: return "general error";
    case 0x08000020: return "data cannot be transferred or stored to the application";
    case 0x08000021: return "data cannot be transferred because of local control";
    case kAbortDeviceState: return "data cannot be transferred because of the present device state";
    default: return "unknown abort code";
  }
}

// ---- PDO mapping -------------------------------------------------------------------------------
std::size_t pdo_length(const PdoMapping& m) noexcept {
  std::size_t bits = 0;
  for (std::size_t i = 0; i < m.entry_count && i < kMaxPdoEntries; ++i) bits += m.entries[i].bits;
  return bits / 8;
}

std::size_t pdo_mapping_sequence(std::uint8_t node, const PdoMapping& m,
                                 std::array<Sdo, kMaxPdoMappingSteps>& steps) noexcept {
  const int k = m.number < 0 ? 0 : (m.number > 3 ? 3 : m.number);
  const auto comm = static_cast<std::uint16_t>((m.transmit ? 0x1800 : 0x1400) + k);
  const auto map = static_cast<std::uint16_t>((m.transmit ? 0x1A00 : 0x1600) + k);
  const std::uint32_t cob = m.transmit ? tpdo_id(k, node) : rpdo_id(k, node);
  const std::size_t count = m.entry_count > kMaxPdoEntries ? kMaxPdoEntries : m.entry_count;
  std::size_t n = 0;
  auto add = [&](std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value) {
    steps[n++] = Sdo{SdoKind::kDownloadRequest, index, sub, size, value};
  };
  add(comm, 1, 4, cob | 0x80000000u);  // invalidate
  add(comm, 2, 1, m.transmission_type);
  add(map, 0, 1, 0);
  for (std::size_t i = 0; i < count; ++i) {
    const PdoEntry& e = m.entries[i];
    add(map, static_cast<std::uint8_t>(i + 1), 4,
        (std::uint32_t{e.index} << 16) | (std::uint32_t{e.subindex} << 8) | e.bits);
  }
  add(map, 0, 1, static_cast<std::uint32_t>(count));
  add(comm, 1, 4, cob);  // validate
  return n;
}

}  // namespace hesa::can::canopen

// CANopen CiA 301 (REFERENCE.md §6): COB-IDs, NMT, SYNC, heartbeat, EMCY, expedited SDO and the
// PDO-mapping sequence, as pure functions between values and frames. No I/O, no Linux header.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/reject.hpp"

namespace hesa::can::canopen {

inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
inline constexpr std::uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
inline constexpr std::uint32_t kSdoResponseBase = 0x580;
inline constexpr std::uint32_t kSdoRequestBase = 0x600;
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr bool valid_node(std::uint32_t node) noexcept { return node >= 1 && node <= 127; }
constexpr std::uint32_t emcy_id(std::uint8_t node) noexcept { return kEmcyBase + node; }
constexpr std::uint32_t tpdo_id(int k, std::uint8_t node) noexcept { return kTpdoBase[k] + node; }
constexpr std::uint32_t rpdo_id(int k, std::uint8_t node) noexcept { return kRpdoBase[k] + node; }
constexpr std::uint32_t sdo_response_id(std::uint8_t node) noexcept {
  return kSdoResponseBase + node;
}
constexpr std::uint32_t sdo_request_id(std::uint8_t node) noexcept { return kSdoRequestBase + node; }
constexpr std::uint32_t heartbeat_id(std::uint8_t node) noexcept { return kHeartbeatBase + node; }

// ---- NMT -------------------------------------------------------------------------------------
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
/// 0x000 [2] command node (node 0 = all nodes). rt-safe.
CanFrame encode_nmt(NmtCommand command, std::uint8_t node) noexcept;
Reject decode_nmt(const CanFrame& frame, NmtCommand& command, std::uint8_t& node) noexcept;

/// 0x080 [0]. rt-safe.
CanFrame encode_sync() noexcept;

// ---- Heartbeat -------------------------------------------------------------------------------
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
std::string_view nmt_state_name(NmtState s) noexcept;
/// 0x700+node [1] state. rt-safe.
CanFrame encode_heartbeat(std::uint8_t node, NmtState state) noexcept;
/// Checks id (0x700+expected_node), length 1, a known state (bit 7, the toggle bit, masked).
Reject decode_heartbeat(const CanFrame& frame, std::uint8_t expected_node, NmtState& state) noexcept;

// ---- EMCY ------------------------------------------------------------------------------------
struct Emergency {
  std::uint16_t error_code = 0;      ///< 0x0000 = error reset / no error
  std::uint8_t error_register = 0;   ///< copy of 0x1001
  std::array<std::uint8_t, 5> manufacturer{};
};
/// 0x080+node [8] code(LE) register mfr[5]. rt-safe.
CanFrame encode_emcy(std::uint8_t node, const Emergency& e) noexcept;
Reject decode_emcy(const CanFrame& frame, std::uint8_t expected_node, Emergency& out) noexcept;
/// A short class name of a CiA 301 error code's high byte ("current", "temperature", …).
std::string_view emcy_class_name(std::uint16_t error_code) noexcept;

// ---- SDO (expedited only) --------------------------------------------------------------------
enum class SdoKind : std::uint8_t {
  kDownloadRequest,   ///< client → server, command 0x23/0x27/0x2B/0x2F (4/3/2/1 bytes)
  kDownloadResponse,  ///< server → client, 0x60
  kUploadRequest,     ///< client → server, 0x40
  kUploadResponse,    ///< server → client, 0x43/0x47/0x4B/0x4F
  kAbort,             ///< either way, 0x80 + 4-byte code
};
struct Sdo {
  SdoKind kind = SdoKind::kDownloadRequest;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;      ///< data bytes 1..4 (download request, upload response)
  std::uint32_t value = 0;    ///< data (LE) or the abort code
};
/// Request on 0x600+node, response on 0x580+node; always 8 bytes (unused bytes zero).
/// size outside 1..4 in a download/upload-response is treated as 4. rt-safe.
CanFrame encode_sdo_request(std::uint8_t node, const Sdo& sdo) noexcept;
CanFrame encode_sdo_response(std::uint8_t node, const Sdo& sdo) noexcept;
/// Server side: decodes a request on 0x600+node.
Reject decode_sdo_request(const CanFrame& frame, std::uint8_t node, Sdo& out) noexcept;
/// Client side: decodes a response on 0x580+node (segmented/block commands → kOutOfRange).
Reject decode_sdo_response(const CanFrame& frame, std::uint8_t node, Sdo& out) noexcept;

/// Common CiA 301 SDO abort codes.
inline constexpr std::uint32_t kAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kAbortUnknownCommand = 0x05040001;
inline constexpr std::uint32_t kAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kAbortWriteOnly = 0x06010001;
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kAbortCannotMap = 0x06040041;
inline constexpr std::uint32_t kAbortLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kAbortNoSubindex = 0x06090011;
inline constexpr std::uint32_t kAbortValueRange = 0x06090030;
inline constexpr std::uint32_t kAbortValueTooHigh = 0x06090031;
inline constexpr std::uint32_t kAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kAbortDeviceState = 0x08000022;
/// Text of an abort code ("object does not exist", …; "unknown abort code" otherwise).
std::string_view sdo_abort_text(std::uint32_t code) noexcept;

// ---- PDO mapping via SDO ---------------------------------------------------------------------
struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t bits = 0;
};
inline constexpr std::size_t kMaxPdoEntries = 8;
/// Upper bound on the downloads one mapping needs: invalidate, type, count 0, entries, count,
/// validate.
inline constexpr std::size_t kMaxPdoMappingSteps = kMaxPdoEntries + 5;
struct PdoMapping {
  bool transmit = false;           ///< TPDO (drive → host) or RPDO (host → drive)
  int number = 0;                  ///< 0..3 (PDO 1..4)
  std::uint8_t transmission_type = 1;  ///< 1..240: every N-th SYNC
  std::array<PdoEntry, kMaxPdoEntries> entries{};
  std::uint8_t entry_count = 0;
};
/// The download sequence of REFERENCE.md §6 for `node`: invalidate COB-ID (bit 31), set the
/// transmission type, count 0, entries, count N, validate. Returns the number of steps written.
std::size_t pdo_mapping_sequence(std::uint8_t node, const PdoMapping& mapping,
                                 std::array<Sdo, kMaxPdoMappingSteps>& steps) noexcept;
/// Bytes a mapping carries (sum of entry bits / 8).
std::size_t pdo_length(const PdoMapping& mapping) noexcept;

}  // namespace hesa::can::canopen

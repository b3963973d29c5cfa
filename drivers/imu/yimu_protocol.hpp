// The yIMU stream protocol v1 (docs/yimu-protocol.md): constants, the frame value type, the
// CRC and the encoder. A pure codec: no I/O, no allocation, no clock.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace hesa::imu {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::uint8_t kReservedDeviceId = 0xFF;  ///< never sent by a device

/// Flag bits (offset 5).
inline constexpr std::uint8_t kFlagChip2Present = 0x01;
inline constexpr std::uint8_t kFlagChip1ReadError = 0x02;  ///< chip 1's 14 bytes are not valid
inline constexpr std::uint8_t kFlagChip2ReadError = 0x04;  ///< chip 2's 14 bytes are not valid
inline constexpr std::uint8_t kFlagsDefined = 0x07;        ///< the other bits must be zero

inline constexpr std::size_t kChipBytes = 14;  ///< ACCEL_XOUT_H .. GYRO_ZOUT_L
inline constexpr std::size_t kSyncBytes = 2;
inline constexpr std::size_t kLengthOffset = 2;
inline constexpr std::size_t kFixedBodyBytes = 9;  ///< version, id, flags, seq(2), time(4)
inline constexpr std::size_t kCrcBytes = 2;
inline constexpr std::size_t kHeaderBytes = 6;  ///< sync, length, version, id, flags

/// The length byte: bytes from the version byte to the last payload byte (CRC excluded).
constexpr std::size_t body_length(bool has_chip2) noexcept {
  return kFixedBodyBytes + kChipBytes * (has_chip2 ? 2u : 1u);
}
/// The whole frame, sync to CRC.
constexpr std::size_t frame_length(bool has_chip2) noexcept {
  return kSyncBytes + 1 + body_length(has_chip2) + kCrcBytes;
}
inline constexpr std::size_t kMinFrameBytes = frame_length(false);  // 28
inline constexpr std::size_t kMaxFrameBytes = frame_length(true);   // 42

/// One chip's 14-byte burst, decoded from big-endian (MPU-6050 register map rev 4.2).
struct ChipRaw {
  std::array<std::int16_t, 3> accel{};  ///< ACCEL_XOUT..ZOUT, LSB
  std::int16_t temperature = 0;         ///< TEMP_OUT, LSB
  std::array<std::int16_t, 3> gyro{};   ///< GYRO_XOUT..ZOUT, LSB
  friend bool operator==(const ChipRaw&, const ChipRaw&) = default;
};

/// One decoded frame.
struct YimuFrame {
  std::uint8_t device_id = 0;
  std::uint8_t flags = 0;
  std::uint16_t seq = 0;             ///< wraps 65535 -> 0
  std::uint32_t device_time_us = 0;  ///< device clock, wraps every 2^32 us (71.6 min)
  ChipRaw chip1;
  ChipRaw chip2;  ///< meaningful only with kFlagChip2Present
  bool has_chip2() const noexcept { return (flags & kFlagChip2Present) != 0; }
  friend bool operator==(const YimuFrame&, const YimuFrame&) = default;
};

/// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor
/// (check value over "123456789" = 0x29B1). rt-safe.
std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF) noexcept;

/// The 14 register bytes of one chip <-> ChipRaw. rt-safe.
void pack_chip(const ChipRaw& chip, std::uint8_t* out14) noexcept;
ChipRaw unpack_chip(const std::uint8_t* in14) noexcept;

/// Writes one frame into `out` and returns its length (28 or 42). The flags are taken as given
/// (undefined bits are cleared); chip 2 is written only with kFlagChip2Present. rt-safe.
std::size_t encode(const YimuFrame& frame, std::span<std::uint8_t, kMaxFrameBytes> out) noexcept;

/// Whether header bytes (sync excluded) describe a frame this decoder understands.
constexpr bool header_valid(std::uint8_t length, std::uint8_t version, std::uint8_t device_id,
                            std::uint8_t flags) noexcept {
  return version == kProtocolVersion && device_id != kReservedDeviceId &&
         (flags & ~kFlagsDefined) == 0 && length == body_length((flags & kFlagChip2Present) != 0);
}

}  // namespace hesa::imu

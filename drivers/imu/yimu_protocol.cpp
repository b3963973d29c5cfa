#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {
namespace {

constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i << 8;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) != 0 ? (crc << 1) ^ 0x1021u : crc << 1;
    }
    table[i] = static_cast<std::uint16_t>(crc & 0xFFFFu);
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();

void put_be16(std::uint8_t* out, std::int16_t value) noexcept {
  const auto u = static_cast<std::uint16_t>(value);
  out[0] = static_cast<std::uint8_t>(u >> 8);
  out[1] = static_cast<std::uint8_t>(u & 0xFFu);
}
std::int16_t get_be16(const std::uint8_t* in) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((in[0] << 8) | in[1]));
}

}  // namespace

std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes, std::uint16_t crc) noexcept {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ b) & 0xFFu]);
  }
  return crc;
}

void pack_chip(const ChipRaw& chip, std::uint8_t* out14) noexcept {
  for (std::size_t i = 0; i < 3; ++i) put_be16(out14 + 2 * i, chip.accel[i]);
  put_be16(out14 + 6, chip.temperature);
  for (std::size_t i = 0; i < 3; ++i) put_be16(out14 + 8 + 2 * i, chip.gyro[i]);
}

ChipRaw unpack_chip(const std::uint8_t* in14) noexcept {
  ChipRaw chip;
  for (std::size_t i = 0; i < 3; ++i) chip.accel[i] = get_be16(in14 + 2 * i);
  chip.temperature = get_be16(in14 + 6);
  for (std::size_t i = 0; i < 3; ++i) chip.gyro[i] = get_be16(in14 + 8 + 2 * i);
  return chip;
}

std::size_t encode(const YimuFrame& frame, std::span<std::uint8_t, kMaxFrameBytes> out) noexcept {
  const std::uint8_t flags = frame.flags & kFlagsDefined;
  const bool chip2 = (flags & kFlagChip2Present) != 0;
  const std::size_t body = body_length(chip2);
  std::uint8_t* p = out.data();
  p[0] = kSync0;
  p[1] = kSync1;
  p[2] = static_cast<std::uint8_t>(body);
  p[3] = kProtocolVersion;
  p[4] = frame.device_id;
  p[5] = flags;
  p[6] = static_cast<std::uint8_t>(frame.seq & 0xFFu);
  p[7] = static_cast<std::uint8_t>(frame.seq >> 8);
  for (std::size_t i = 0; i < 4; ++i) {
    p[8 + i] = static_cast<std::uint8_t>((frame.device_time_us >> (8 * i)) & 0xFFu);
  }
  pack_chip(frame.chip1, p + 12);
  if (chip2) pack_chip(frame.chip2, p + 12 + kChipBytes);
  const std::size_t crc_at = kLengthOffset + 1 + body;
  const std::uint16_t crc = crc16_ccitt(std::span<const std::uint8_t>(p + kLengthOffset, 1 + body));
  p[crc_at] = static_cast<std::uint8_t>(crc >> 8);
  p[crc_at + 1] = static_cast<std::uint8_t>(crc & 0xFFu);
  return crc_at + kCrcBytes;
}

}  // namespace hesa::imu

// A classic CAN 2.0 frame as a plain value (no Linux header): what the codecs produce and
// consume and what every bus moves. The SocketCAN transport converts to and from `struct
// can_frame` in socketcan_bus.cpp only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace hesa::can {

inline constexpr std::size_t kMaxDataBytes = 8;
inline constexpr std::uint32_t kStandardIdMask = 0x7FF;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;

struct CanFrame {
  std::uint32_t id = 0;        ///< 11-bit (standard) or 29-bit (extended) identifier
  std::uint8_t length = 0;     ///< DLC, 0..8
  bool extended = false;       ///< 29-bit identifier
  bool remote = false;         ///< remote transmission request
  bool error = false;          ///< an error frame reported by the controller/driver (S28)
  std::array<std::uint8_t, kMaxDataBytes> data{};
  std::int64_t stamp_ns = 0;   ///< receive time (bus clock), 0 when unknown

  /// A standard data frame with the given bytes (at most 8; more is a programming error and is
  /// truncated to 8).
  static constexpr CanFrame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    CanFrame f;
    f.id = id & kStandardIdMask;
    for (std::uint8_t b : bytes) {
      if (f.length == kMaxDataBytes) break;
      f.data[f.length++] = b;
    }
    return f;
  }

  /// Same identifier, flags and payload (the receive stamp is not compared).
  friend constexpr bool operator==(const CanFrame& a, const CanFrame& b) noexcept {
    if (a.id != b.id || a.length != b.length || a.extended != b.extended ||
        a.remote != b.remote || a.error != b.error) {
      return false;
    }
    for (std::size_t i = 0; i < a.length && i < kMaxDataBytes; ++i) {
      if (a.data[i] != b.data[i]) return false;
    }
    return true;
  }
};

/// "0x601 [8] 2B 40 60 00 06 00 00 00" (candump style; not rt-safe: allocates).
std::string to_string(const CanFrame& frame);

}  // namespace hesa::can

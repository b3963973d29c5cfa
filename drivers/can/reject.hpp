// Why a received frame was refused (S29). Shared by every codec and actuator: a rejected frame
// is counted, never decoded into a command or a measurement.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hesa::can {

enum class Reject : std::uint8_t {
  kNone = 0,       ///< accepted
  kWrongLength,    ///< DLC does not match the frame type
  kUnknownId,      ///< no configured drive uses this identifier
  kWrongNode,      ///< the payload names another node than the identifier it arrived on
  kOutOfRange,     ///< decodes to a value outside its plausible range (or an unknown code)
  kBadFlags,       ///< remote, extended or error frame where a data frame was expected
  kUnexpected,     ///< valid frame that answers nothing we asked (e.g. SDO reply to another index)
};
inline constexpr std::size_t kRejectKinds = 7;

inline constexpr std::array<std::string_view, kRejectKinds> kRejectNames = {
    "accepted", "wrong_length", "unknown_id", "wrong_node", "out_of_range", "bad_flags",
    "unexpected"};

constexpr std::string_view reject_name(Reject r) noexcept {
  const auto i = static_cast<std::size_t>(r);
  return i < kRejectKinds ? kRejectNames[i] : std::string_view{"?"};
}

/// Counters per reason (index = Reject value; [0] counts accepted frames).
struct RejectCounters {
  std::array<std::uint32_t, kRejectKinds> count{};
  void add(Reject r) noexcept { ++count[static_cast<std::size_t>(r)]; }  // rt-safe
  std::uint32_t rejected() const noexcept {                               // rt-safe
    std::uint32_t n = 0;
    for (std::size_t i = 1; i < kRejectKinds; ++i) n += count[i];
    return n;
  }
  std::uint32_t accepted() const noexcept { return count[0]; }
};

}  // namespace hesa::can

// The raw-log v1 time rule the streaming and the parallel reader share: rows in non-decreasing
// t_ns, and no forward step of more than 60 s between two rows.
#pragma once

#include <cstdint>
#include <string>

namespace hesa::log::detail {

/// A forward step of t_ns between consecutive rows larger than this cannot come from a recording
/// (every device silent for a minute): a corrupt time stamp. Refused at its row, so that a replay
/// never ticks through the gap (one corrupt stamp would otherwise be centuries of ticks).
inline constexpr std::uint64_t kMaxRowGapNs = 60'000'000'000;

inline bool gap_too_large(std::int64_t previous, std::int64_t t_ns) noexcept {
  return t_ns > previous &&
         static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(previous) > kMaxRowGapNs;
}

inline std::string time_jump_message(std::int64_t previous, std::int64_t t_ns) {
  const auto gap_s =
      static_cast<double>(static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(previous)) *
      1e-9;
  return "time jump: t_ns " + std::to_string(t_ns) + " is " + std::to_string(gap_s) +
         " s after the previous row's " + std::to_string(previous) +
         " (more than 60 s): a corrupt time stamp; rows of one recording follow each other "
         "within milliseconds";
}

}  // namespace hesa::log::detail

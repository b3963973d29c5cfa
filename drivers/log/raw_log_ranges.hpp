// What the raw-log v1 reader and writer share: the int16 register range and the allowed
// full-scale ranges of the `accel_range_g` / `gyro_range_dps` metadata.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <optional>
#include <string>

namespace hesa::log::detail {

inline constexpr std::int64_t kInt16Min = -32768;
inline constexpr std::int64_t kInt16Max = 32767;

/// "2, 4, 8, 16": the allowed values, for messages.
inline std::string allowed_list(const std::array<int, 4>& allowed) {
  std::string s;
  for (int a : allowed) {
    if (!s.empty()) s += ", ";
    s += std::to_string(a);
  }
  return s;
}

/// The metadata value as one of the allowed ranges; nullopt if it is not exactly one.
inline std::optional<int> parse_range(const std::string& value, const std::array<int, 4>& allowed) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || ptr != value.data() + value.size() ||
      std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    return std::nullopt;
  }
  return v;
}

}  // namespace hesa::log::detail

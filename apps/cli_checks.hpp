// Validators for the numeric command-line options: CLI11's Range and PositiveNumber let NaN
// through (every comparison with NaN is false), so `--duration nan` would run forever. These
// refuse NaN and +-inf along with values outside the range.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>

namespace hesa::app {

/// A finite number in [min, max]. The message names the value and the range.
inline CLI::Validator finite_range(double min, double max) {
  const std::string what = "a finite number in [" + CLI::detail::to_string(min) + ", " +
                           CLI::detail::to_string(max) + "]";
  return CLI::Validator(
      [min, max, what](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v) || !std::isfinite(v) || !(v >= min && v <= max)) {
          return "value " + input + " is not " + what;
        }
        return {};
      },
      "FINITE in [" + CLI::detail::to_string(min) + ", " + CLI::detail::to_string(max) + "]");
}

/// The longest duration a command accepts, s (a bound so that seconds convert to int64 ns).
inline constexpr double kMaxDurationS = 1e7;  // 115 days

}  // namespace hesa::app

// Physical constants and the one place where degrees and radians are converted.
#pragma once

#include <cstdint>
#include <numbers>

namespace hesa {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
/// Standard gravity (CGPM 1901), m/s².
inline constexpr double kStandardGravity_m_s2 = 9.80665;
inline constexpr std::int64_t kNsPerS = 1'000'000'000;

constexpr double deg_to_rad(double deg) noexcept { return deg * kRadPerDeg; }
constexpr double rad_to_deg(double rad) noexcept { return rad * kDegPerRad; }
constexpr double ns_to_s(std::int64_t ns) noexcept { return static_cast<double>(ns) * 1e-9; }
constexpr std::int64_t s_to_ns(double s) noexcept {
  return static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace hesa

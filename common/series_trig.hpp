// Trigonometry on the control tick without libm calls, where the argument is known to be small
// or a cycle fraction: truncated Taylor series whose truncation error is far below the rounding
// of a double (each bound is stated and tested against libm in tests/unit/gait/
// test_series_trig.cpp). A libm sin / atan2 costs 80–150 instructions per call; these cost
// 10–35. rt-safe, header-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "common/units.hpp"

namespace hesa {

/// Largest |angle| (rad) that sin_cos_small_angle() accepts.
inline constexpr double kSmallAngleMaxRad = 0.25;
/// Largest |angle| (rad) that sin_cos_tiny_angle() accepts.
inline constexpr double kTinyAngleMaxRad = 0.0625;

/// `c` as a T: a double, or a pair with c in both lanes (a 16-byte constant, not a broadcast).
template <class T>
constexpr T splat(double c) noexcept {
  if constexpr (std::is_floating_point_v<T>) {
    return c;
  } else {
    return T{c, c};
  }
}

/// sin and cos of |a| ≤ kSmallAngleMaxRad (Taylor series to a^11 / a^12, truncation
/// < |a|^13/13! < 3e-18 (sin) and |a|^14/14! < 1e-19 (cos)), and of |a| ≤ kTinyAngleMaxRad two
/// terms shorter (to a^9 / a^8, truncation < |a|^11/11! < 2e-21 and |a|^10/10! < 3e-19), for a
/// double or for both lanes of a DoublePair (common/double_pair.hpp; the oscillator's harmonics
/// two at a time). Evaluated as
///   sin a = a + (a·x)·((s1 + s2·x) + x²·(s3 + s4·x) + …),  cos a = 1 + x·((c1 + c2·x) + x²·…),
/// x = a² (Estrin form: a dependency chain about half as long as Horner's); the leading 1 or a
/// is added last, so the result stays within rounding (tested in test_series_trig).
template <class T>
inline void sin_cos_tiny_angle(const T& a, T& sin_a, T& cos_a) noexcept {
  const T x = a * a;
  const T x2 = x * x;
  sin_a = a + (a * x) * ((splat<T>(-1.0 / 6.0) + x * splat<T>(1.0 / 120.0)) +
                         x2 * (splat<T>(-1.0 / 5040.0) + x * splat<T>(1.0 / 362880.0)));
  cos_a = splat<T>(1.0) + x * ((splat<T>(-0.5) + x * splat<T>(1.0 / 24.0)) +
                               x2 * (splat<T>(-1.0 / 720.0) + x * splat<T>(1.0 / 40320.0)));
}
template <class T>
inline void sin_cos_small_angle(const T& a, T& sin_a, T& cos_a) noexcept {
  const T x = a * a;
  const T x2 = x * x;
  sin_a = a + (a * x) * ((splat<T>(-1.0 / 6.0) + x * splat<T>(1.0 / 120.0)) +
                         x2 * ((splat<T>(-1.0 / 5040.0) + x * splat<T>(1.0 / 362880.0)) +
                               x2 * splat<T>(-1.0 / 39916800.0)));
  cos_a = splat<T>(1.0) +
          x * ((splat<T>(-0.5) + x * splat<T>(1.0 / 24.0)) +
               x2 * ((splat<T>(-1.0 / 720.0) + x * splat<T>(1.0 / 40320.0)) +
                     x2 * (splat<T>(-1.0 / 3628800.0) + x * splat<T>(1.0 / 479001600.0))));
}

/// Largest |r| that atan_small() accepts.
inline constexpr double kAtanSmallMax = 0.125;

/// atan(r) for |r| ≤ kAtanSmallMax: the odd series to r^17, relative truncation
/// < r^18/19 < 3e-18; evaluated as r + (r·x)·Q(x), x = r², Q in Estrin form (a dependency
/// chain of 7 operations instead of Horner's 17; r added last, so within rounding).
inline double atan_small(double r) noexcept {
  const double x = r * r;
  const double x2 = x * x;
  const double x4 = x2 * x2;
  const double q = ((-1.0 / 3.0 + x * (1.0 / 5.0)) + x2 * (-1.0 / 7.0 + x * (1.0 / 9.0))) +
                   x4 * ((-1.0 / 11.0 + x * (1.0 / 13.0)) + x2 * (-1.0 / 15.0 + x * (1.0 / 17.0)));
  return r + (r * x) * q;
}

/// sin(2π·x) for a cycle fraction x (any finite x; fastest for |x| < 1.5). The reduction works
/// in cycles and is exact (subtracting an integer or ½ from x, Sterbenz), so the only rounding
/// is that of 2π·x' with |x'| ≤ ⅛ and of the series: absolute error < 3e-16, as small as
/// std::sin(2π·x) (whose argument 2π·x is itself rounded, by up to 4.4e-16 at |x| ≈ 1).
inline double sin_cycles(double x) noexcept {
  // To [−½, ½].
  if (x >= 0.5 && x < 1.5) {
    x -= 1.0;
  } else if (x < -0.5 && x >= -1.5) {
    x += 1.0;
  } else if (!(x >= -0.5 && x < 0.5)) {
    x -= std::round(x);
  }
  // To [−¼, ¼]: sin 2π(½ − x) = sin 2πx.
  if (x > 0.25) {
    x = 0.5 - x;
  } else if (x < -0.25) {
    x = -0.5 - x;
  }
  constexpr double kTwoPi = 2.0 * kPi;
  const double magnitude = std::abs(x);
  // Both series as leading term + correction, the correction's polynomial in Estrin form (a
  // dependency chain about half as long as Horner's; the leading term added last).
  if (magnitude <= 0.125) {
    // |θ| ≤ π/4: sin to θ^15, truncation < (π/4)^17/17! < 5e-17.
    const double t = kTwoPi * x;
    const double u = t * t;
    const double u2 = u * u;
    const double u4 = u2 * u2;
    const double q =
        ((-1.0 / 6.0 + u * (1.0 / 120.0)) + u2 * (-1.0 / 5040.0 + u * (1.0 / 362880.0))) +
        u4 * ((-1.0 / 39916800.0 + u * (1.0 / 6227020800.0)) + u2 * (-1.0 / 1307674368000.0));
    return t + (t * u) * q;
  }
  // ⅛ < |x| ≤ ¼: sin 2πx = ±cos 2π(¼ − |x|) (¼ − |x| exact), |θ| < π/4: cos to θ^16,
  // truncation < (π/4)^18/18! < 3e-18.
  const double t = kTwoPi * (0.25 - magnitude);
  const double u = t * t;
  const double u2 = u * u;
  const double u4 = u2 * u2;
  const double q = ((-0.5 + u * (1.0 / 24.0)) + u2 * (-1.0 / 720.0 + u * (1.0 / 40320.0))) +
                   u4 * ((-1.0 / 3628800.0 + u * (1.0 / 479001600.0)) +
                         u2 * (-1.0 / 87178291200.0 + u * (1.0 / 20922789888000.0)));
  const double c = 1.0 + u * q;
  return x < 0.0 ? -c : c;
}

}  // namespace hesa

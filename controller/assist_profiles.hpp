// Torque profiles of the assist strategies, as pure functions of the gait phase (or of time on
// the bench). Magnitudes are in the strategy's torque unit (Nm, or Nm/kg before the wearer's
// mass is applied); + is the flexion direction (REFERENCE.md §1).
#pragma once

#include <cmath>

#include "common/series_trig.hpp"
#include "common/units.hpp"

namespace hesa::controller {

/// [0, 1) wrap.
inline double wrap_cycle(double x) noexcept {
  x -= std::floor(x);
  return x >= 1.0 ? 0.0 : x;
}

/// C¹ smooth step 0 → 1 on [0, 1] (cubic Hermite with zero end slopes).
inline double smooth_step(double x) noexcept {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

/// A torque burst over the gait cycle: rises from `onset` to `peak` and falls to zero at
/// `offset` (fractions of the cycle, may wrap through heel strike). Returns [0, 1].
inline double burst_shape(double phase, double onset, double peak, double offset) noexcept {
  const double rise = wrap_cycle(peak - onset);
  const double fall = wrap_cycle(offset - peak);
  const double d = wrap_cycle(phase - onset);
  if (rise > 0.0 && d < rise) return smooth_step(d / rise);
  if (fall > 0.0 && d < rise + fall) return smooth_step(1.0 - (d - rise) / fall);
  return 0.0;
}

/// The HESA phase-oscillator torque: τ = peak·[sin(2π(φ − shift)) + r₂·sin(4π(φ − shift₂))]
/// normalised so that its maximum magnitude over the cycle is `peak` when r₂ = 0.
inline double phase_oscillator_shape(double phase, double shift, double second_ratio,
                                     double second_shift) noexcept {
  // sin_cycles(x) = sin 2πx by a series (common/series_trig.hpp), not a libm call per tick.
  const double first = sin_cycles(phase - shift);
  if (second_ratio == 0.0) return first;  // the default: no second sine to evaluate
  return first + second_ratio * sin_cycles(2.0 * (phase - second_shift));
}

}  // namespace hesa::controller

// A synthetic hip flexion trajectory with known phase for the gait tests: a normative-shaped
// periodic curve (peak flexion late in swing, peak extension near toe-off) whose stride frequency
// may change over time. Independent of the estimators under test.
#pragma once

#include <cmath>
#include <vector>

#include "common/units.hpp"

namespace hesa::test {

struct SyntheticGait {
  // θ(φ) in degrees as a Fourier series of the gait phase φ (0 = heel strike).
  static double flexion_deg(double phase) {
    const double w = 2.0 * kPi * phase;
    return 8.0 + 22.0 * std::cos(w - 2.0 * kPi * 0.90) + 4.0 * std::cos(2.0 * w - 1.2) +
           1.0 * std::cos(3.0 * w + 0.4);
  }
  static double flexion_slope_deg(double phase) {  // dθ/dφ, degrees per cycle
    const double w = 2.0 * kPi * phase;
    return -2.0 * kPi *
           (22.0 * std::sin(w - 2.0 * kPi * 0.90) + 8.0 * std::sin(2.0 * w - 1.2) +
            3.0 * std::sin(3.0 * w + 0.4));
  }
  /// The phase of maximum flexion, found numerically.
  static double max_flexion_phase() {
    double best = 0.0;
    double best_value = -1e9;
    for (int i = 0; i < 100000; ++i) {
      const double p = i / 100000.0;
      if (flexion_deg(p) > best_value) {
        best_value = flexion_deg(p);
        best = p;
      }
    }
    return best;
  }
};

struct GaitSample {
  double t_s, phase, flexion_rad, velocity_rad_s;
  bool walking;
};

/// Walks with frequency f(t) (Hz; 0 = standing still at the heel-strike posture).
template <typename FreqFn>
std::vector<GaitSample> make_gait(double duration_s, double dt_s, FreqFn freq_hz,
                                  double noise_deg = 0.0, unsigned seed = 1) {
  std::vector<GaitSample> out;
  double phase = 0.0;
  unsigned state = seed;
  auto noise = [&]() {
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / 16777216.0 - 0.5) * 2.0 * noise_deg;
  };
  for (double t = 0.0; t < duration_s; t += dt_s) {
    const double f = freq_hz(t);
    const double q = SyntheticGait::flexion_deg(phase) + noise();
    const double v = SyntheticGait::flexion_slope_deg(phase) * f + 5.0 * noise();
    out.push_back({t, phase, deg_to_rad(q), deg_to_rad(v), f > 0.0});
    phase += f * dt_s;
    phase -= std::floor(phase);
  }
  return out;
}

}  // namespace hesa::test

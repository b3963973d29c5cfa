#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "gait/gait_phase.hpp"
#include "synthetic_gait.hpp"

namespace hesa::gait {
namespace {

constexpr double kDt = 0.002;

double phase_error(double a, double b) {
  double d = a - b;
  d -= std::round(d);
  return d;
}

struct Score {
  double rmse = 0.0;
  int samples = 0;
  double converged_after_s = -1.0;
};

Score run(PhaseMethod method, const std::vector<test::GaitSample>& gait, double score_from_s) {
  GaitPhaseConfig c;
  c.method = method;
  c.max_flexion_phase = test::SyntheticGait::max_flexion_phase();
  GaitPhaseEstimator est(c);
  Score s;
  double sum = 0.0;
  for (const auto& g : gait) {
    const auto& out = est.update(g.flexion_rad, g.velocity_rad_s, kDt);
    if (out.valid && s.converged_after_s < 0) s.converged_after_s = g.t_s;
    if (g.t_s >= score_from_s && out.valid) {
      const double e = phase_error(out.phase, g.phase);
      sum += e * e;
      ++s.samples;
    }
  }
  s.rmse = s.samples ? std::sqrt(sum / s.samples) : 1.0;
  std::printf("method %d: rmse %.4f over %d samples, valid from %.2f s\n", static_cast<int>(method),
              s.rmse, s.samples, s.converged_after_s);
  return s;
}

TEST(GaitPhase, PortraitSteadyWalkingIsAccurate) {
  const auto gait = test::make_gait(60.0, kDt, [](double) { return 0.9; });
  const Score s = run(PhaseMethod::kPhasePortrait, gait, 10.0);
  EXPECT_GT(s.samples, 20000);
  EXPECT_LT(s.rmse, 0.02) << "phase RMSE (cycle fraction)";
  // Walking from t=0 at 0.9 Hz: valid within 3 strides (3.3 s).
  EXPECT_GT(s.converged_after_s, 0.0);
  EXPECT_LT(s.converged_after_s, 3.0 / 0.9 + 0.1);
}

TEST(GaitPhase, PortraitFollowsSpeedChanges) {
  // Frequency ramps 0.75 → 1.05 Hz and back over a minute.
  const auto gait = test::make_gait(
      60.0, kDt, [](double t) { return 0.9 + 0.15 * std::sin(2.0 * kPi * t / 30.0); }, 0.3);
  const Score s = run(PhaseMethod::kPhasePortrait, gait, 8.0);
  EXPECT_LT(s.rmse, 0.03);
}

TEST(GaitPhase, AdaptiveOscillatorSteadyWalking) {
  const auto gait = test::make_gait(
      60.0, kDt, [](double) { return 0.9; }, 0.3);
  const Score s = run(PhaseMethod::kAdaptiveOscillator, gait, 20.0);
  EXPECT_GT(s.samples, 10000);
  EXPECT_LT(s.rmse, 0.03);
}

TEST(GaitPhase, AdaptiveOscillatorLearnsFrequency) {
  AdaptiveOscillatorConfig c;
  AdaptiveOscillator ao(c);
  const auto gait = test::make_gait(40.0, kDt, [](double) { return 1.1; });
  for (const auto& g : gait) ao.update(g.flexion_rad, kDt);
  EXPECT_NEAR(ao.state().omega_rad_s / (2.0 * kPi), 1.1, 0.02);
  // Reconstruction error small once locked.
  EXPECT_LT(std::abs(ao.state().error_rad), deg_to_rad(4.0));
}

/// The adaptive oscillator written out plainly (Ronsse et al. 2011, as adaptive_oscillator.hpp
/// describes it): one harmonic at a time, libm sin/cos of every phase each tick, a division by
/// Σ|a_i|. The packed implementation (two harmonics at a time, rotation series, a cached
/// reciprocal) must follow it to rounding.
struct ReferenceOscillator {
  explicit ReferenceOscillator(const AdaptiveOscillatorConfig& c)
      : config(c), n(static_cast<std::size_t>(c.harmonics)) {
    omega = 2.0 * kPi * c.initial_frequency_hz;
    for (std::size_t i = 0; i < n; ++i) amplitude[i] = 0.01;
  }
  void update(double q, double dt) {
    const double e = q - estimate;
    double amplitude_sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) amplitude_sum += std::abs(amplitude[i]);
    const double coupling = e / std::max(amplitude_sum, 1e-3);
    const double omega_step = config.frequency_gain * coupling * std::cos(phase[0]);
    offset += dt * config.amplitude_gain * e;
    estimate = offset;
    for (std::size_t i = 0; i < n; ++i) {
      const double rate =
          static_cast<double>(i + 1) * omega + config.phase_gain * coupling * std::cos(phase[i]);
      amplitude[i] += dt * config.amplitude_gain * e * std::sin(phase[i]);
      phase[i] = std::fmod(phase[i] + dt * rate + 2.0 * kPi, 2.0 * kPi);
      estimate += amplitude[i] * std::sin(phase[i]);
    }
    omega = std::clamp(omega + dt * omega_step, 2.0 * kPi * config.min_frequency_hz,
                       2.0 * kPi * config.max_frequency_hz);
  }
  AdaptiveOscillatorConfig config;
  std::size_t n;
  double omega = 0.0;
  double offset = 0.0;
  double estimate = 0.0;
  std::array<double, kMaxOscillatorHarmonics> phase{};
  std::array<double, kMaxOscillatorHarmonics> amplitude{};
};

TEST(AdaptiveOscillator, PackedUpdateFollowsThePlainEquationsForEveryHarmonicCount) {
  // 0.9 Hz walking, then 1.9 Hz (steps of the upper harmonics beyond the short series: the
  // packed update's exact per-harmonic path), 30 s each.
  auto gait = test::make_gait(30.0, kDt, [](double) { return 0.9; });
  const auto fast = test::make_gait(30.0, kDt, [](double) { return 1.9; });
  gait.insert(gait.end(), fast.begin(), fast.end());
  for (std::int64_t harmonics = 1; harmonics <= 6; ++harmonics) {
    AdaptiveOscillatorConfig c;
    c.harmonics = harmonics;
    c.min_frequency_hz = 0.3;  // the band given (not derived): 1.9 Hz inside it
    c.max_frequency_hz = 2.0;
    AdaptiveOscillator packed(c);
    ReferenceOscillator reference(c);
    double worst_estimate = 0.0;
    double worst_omega = 0.0;
    for (const auto& g : gait) {
      packed.update(g.flexion_rad, kDt);
      reference.update(g.flexion_rad, kDt);
      worst_estimate =
          std::max(worst_estimate, std::abs(packed.state().estimate_rad - reference.estimate));
      worst_omega = std::max(worst_omega, std::abs(packed.state().omega_rad_s - reference.omega));
    }
    std::printf(
        "harmonics %lld: worst |estimate difference| %.3g rad, |omega difference| %.3g rad/s\n",
        static_cast<long long>(harmonics), worst_estimate, worst_omega);
    // Rounding only (the estimate is ≈ 0.4 rad; a real difference of the update would be
    // orders of magnitude larger), and the oscillators above N stay zero.
    EXPECT_LT(worst_estimate, 1e-9) << harmonics;
    EXPECT_LT(worst_omega, 1e-9) << harmonics;
    for (std::size_t i = static_cast<std::size_t>(harmonics); i < kMaxOscillatorHarmonics; ++i) {
      EXPECT_EQ(packed.state().amplitude_rad[i], 0.0) << harmonics;
      EXPECT_EQ(packed.state().phase_rad[i], 0.0) << harmonics;
    }
  }
}

TEST(GaitPhase, QuietStandingWithWeightShiftIsNotWalking) {
  // Standing with ±3° slow sway of the hip (weight shifting) for 60 s.
  GaitPhaseEstimator est(GaitPhaseConfig{});
  int valid_ticks = 0;
  int walking_ticks = 0;
  for (double t = 0.0; t < 60.0; t += kDt) {
    const double q = deg_to_rad(3.0 * std::sin(2.0 * kPi * 0.4 * t) + 1.0 * std::sin(5.1 * t));
    const double v =
        deg_to_rad(3.0 * 2.0 * kPi * 0.4 * std::cos(2.0 * kPi * 0.4 * t) + 5.1 * std::cos(5.1 * t));
    const auto& out = est.update(q, v, kDt);
    valid_ticks += out.valid;
    walking_ticks += out.walking;
  }
  EXPECT_EQ(valid_ticks, 0);
  EXPECT_EQ(walking_ticks, 0);
}

TEST(GaitPhase, StopsAndRestarts) {
  // Walk 20 s, stand 10 s, walk 20 s.
  const auto gait =
      test::make_gait(50.0, kDt, [](double t) { return (t < 20.0 || t >= 30.0) ? 0.9 : 0.0; });
  GaitPhaseConfig c;
  c.max_flexion_phase = test::SyntheticGait::max_flexion_phase();
  GaitPhaseEstimator est(c);
  bool walking_during_stop = false;
  double first_valid_after_restart = -1.0;
  for (const auto& g : gait) {
    const auto& out = est.update(g.flexion_rad, g.velocity_rad_s, kDt);
    if (g.t_s > 23.0 && g.t_s < 30.0 && out.walking) walking_during_stop = true;
    if (g.t_s >= 30.0 && out.valid && first_valid_after_restart < 0) {
      first_valid_after_restart = g.t_s;
    }
  }
  EXPECT_FALSE(walking_during_stop) << "walking must end within the stop timeout";
  ASSERT_GT(first_valid_after_restart, 30.0);
  EXPECT_LT(first_valid_after_restart - 30.0, 3.0 / 0.9 + 0.1) << "within 3 strides";
}

TEST(GaitPhase, PhaseIncreasesWithinEachStride) {
  const auto gait = test::make_gait(
      40.0, kDt, [](double) { return 1.0; }, 0.5);
  GaitPhaseEstimator est(GaitPhaseConfig{});
  double last = -1.0;
  int backwards = 0;
  int heel_strikes = 0;
  for (const auto& g : gait) {
    const auto& out = est.update(g.flexion_rad, g.velocity_rad_s, kDt);
    if (!out.valid) {
      last = -1.0;
      continue;
    }
    if (out.events & static_cast<std::uint8_t>(GaitEvent::kHeelStrike)) {
      ++heel_strikes;
    } else if (last >= 0.0 && out.phase < last) {
      ++backwards;
    }
    last = out.phase;
  }
  EXPECT_EQ(backwards, 0);
  EXPECT_NEAR(heel_strikes, 37, 2);  // 40 strides minus convergence
}

TEST(GaitPhase, NonFiniteInputResetsAndNeverOutputsNaN) {
  const auto gait = test::make_gait(20.0, kDt, [](double) { return 0.9; });
  GaitPhaseEstimator est(GaitPhaseConfig{});
  for (std::size_t i = 0; i < gait.size(); ++i) {
    const double q = (i == gait.size() / 2) ? std::nan("") : gait[i].flexion_rad;
    const auto& out = est.update(q, gait[i].velocity_rad_s, kDt);
    ASSERT_TRUE(std::isfinite(out.phase));
    ASSERT_TRUE(std::isfinite(out.frequency_hz));
    if (i == gait.size() / 2) {
      EXPECT_FALSE(out.valid);
      EXPECT_FALSE(out.walking);
    }
  }
}

TEST(GaitEvents, S26_StridePeriodOutsideWindowIsRejected) {
  GaitEventsConfig c;
  GaitEvents ev(c);
  // 6 strides at 1.0 s, then one stride at 0.6 s (ratio 0.6 < 0.7): rejected, walking drops.
  double phase = 0.0;
  bool rejected = false;
  bool walking_before = false;
  for (double t = 0.0; t < 6.6; t += kDt) {
    const double f = t < 6.0 ? 1.0 : 1.0 / 0.6;
    const double q = deg_to_rad(test::SyntheticGait::flexion_deg(phase));
    const double v = deg_to_rad(test::SyntheticGait::flexion_slope_deg(phase) * f);
    if (t > 5.5 && t < 5.9) walking_before = walking_before || ev.state().walking;
    const auto e = ev.update(q, v, kDt);
    if (e & static_cast<std::uint8_t>(GaitEvent::kStrideRejected)) rejected = true;
    phase += f * kDt;
    phase -= std::floor(phase);
  }
  EXPECT_TRUE(walking_before);
  EXPECT_TRUE(rejected);
  EXPECT_FALSE(ev.state().walking);
}

TEST(GaitEvents, ExtremaAlternateSoAVelocityWiggleAtMaxFlexionIsNotASecondStride) {
  // A stride of 1 s with a heel-strike vibration: just after maximum flexion the velocity
  // swings back above +hysteresis for 30 ms (angle still in the upper part of the range), as
  // on the real walking log. One maximum flexion per stride, every stride plausible, walking.
  GaitEventsConfig c;
  GaitEvents ev(c);
  double phase = 0.0;
  int max_flexion = 0, rejected = 0;
  const double peak = test::SyntheticGait::max_flexion_phase();
  for (double t = 0.0; t < 8.0; t += kDt) {
    const double q = deg_to_rad(test::SyntheticGait::flexion_deg(phase));
    double v = deg_to_rad(test::SyntheticGait::flexion_slope_deg(phase));
    const double since_peak = phase - peak;
    if (since_peak > 0.02 && since_peak < 0.05) v = deg_to_rad(40.0);  // the wiggle
    const auto e = ev.update(q, v, kDt);
    if (t > 2.0 && (e & static_cast<std::uint8_t>(GaitEvent::kMaxFlexion))) ++max_flexion;
    if (e & static_cast<std::uint8_t>(GaitEvent::kStrideRejected)) ++rejected;
    phase += kDt;
    phase -= std::floor(phase);
  }
  EXPECT_EQ(max_flexion, 6);  // t in (2, 8): one per stride
  EXPECT_EQ(rejected, 0);
  EXPECT_TRUE(ev.state().walking);
}

}  // namespace
}  // namespace hesa::gait

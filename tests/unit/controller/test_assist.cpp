#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/assist_profiles.hpp"
#include "controller/assist_strategy.hpp"

namespace hesa::controller {
namespace {

constexpr double kDt = 0.002;
constexpr double kMass = 80.0;

std::array<LegState, kSideCount> walking_legs(double phase_left, double phase_right) {
  std::array<LegState, kSideCount> legs{};
  for (auto& l : legs) {
    l.present = true;
    l.angles_valid = true;
    l.phase_valid = true;
    l.walking = true;
    l.phase_confidence = 1.0;
  }
  legs[0].gait_phase = phase_left;
  legs[1].gait_phase = phase_right;
  return legs;
}

// Runs the controller long enough for the ramp to finish, then one tick at the given phase.
double torque_at(const AssistConfig& c, double phase, Side side = Side::kRight) {
  AssistController ac(c, kMass, kDt);
  std::array<double, kSideCount> tau{};
  const auto legs = walking_legs(phase, phase);
  for (int i = 0; i < static_cast<int>(c.ramp_in_s / kDt) + 10; ++i) ac.step(legs, true, tau);
  return tau[index(side)];
}

TEST(AssistProfiles, BurstShape) {
  EXPECT_DOUBLE_EQ(burst_shape(0.45, 0.45, 0.60, 0.80), 0.0);
  EXPECT_DOUBLE_EQ(burst_shape(0.60, 0.45, 0.60, 0.80), 1.0);
  EXPECT_NEAR(burst_shape(0.525, 0.45, 0.60, 0.80), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(burst_shape(0.85, 0.45, 0.60, 0.80), 0.0);
  EXPECT_DOUBLE_EQ(burst_shape(0.20, 0.45, 0.60, 0.80), 0.0);
  // Wrapping through heel strike: onset 0.9, peak 0.05, offset 0.3.
  EXPECT_DOUBLE_EQ(burst_shape(0.05, 0.90, 0.05, 0.30), 1.0);
  EXPECT_GT(burst_shape(0.98, 0.90, 0.05, 0.30), 0.5);
  EXPECT_GT(burst_shape(0.15, 0.90, 0.05, 0.30), 0.5);
  EXPECT_DOUBLE_EQ(burst_shape(0.50, 0.90, 0.05, 0.30), 0.0);
}

TEST(AssistStrategy, ZeroIsTransparent) {
  AssistConfig c;
  c.strategy = StrategyKind::kZero;
  for (double p = 0.0; p < 1.0; p += 0.1) EXPECT_EQ(torque_at(c, p), 0.0);
}

TEST(AssistStrategy, HesaPhaseShape) {
  AssistConfig c;
  c.strategy = StrategyKind::kHesaPhase;
  c.torque_unit = TorqueUnit::kNmPerKg;
  c.hesa_phase.peak_torque = {0.1};
  c.hesa_phase.phase_shift = 0.35;
  EXPECT_NEAR(torque_at(c, 0.60), 0.1 * kMass, 1e-9);   // flexion peak at shift + 0.25
  EXPECT_NEAR(torque_at(c, 0.10), -0.1 * kMass, 1e-9);  // extension peak half a cycle earlier
  EXPECT_NEAR(torque_at(c, 0.35), 0.0, 1e-9);
  c.torque_unit = TorqueUnit::kNm;
  c.hesa_phase.peak_torque = {5.0};
  EXPECT_NEAR(torque_at(c, 0.60), 5.0, 1e-9);
}

TEST(AssistStrategy, SplineProfileShape) {
  AssistConfig c;
  c.strategy = StrategyKind::kSplineProfile;
  c.torque_unit = TorqueUnit::kNm;
  c.spline_profile.extension_peak_torque = {6.0};
  c.spline_profile.flexion_peak_torque = {4.0};
  EXPECT_NEAR(torque_at(c, 0.05), -6.0, 1e-9);
  EXPECT_NEAR(torque_at(c, 0.60), 4.0, 1e-9);
  EXPECT_NEAR(torque_at(c, 0.40), 0.0, 1e-9);
  EXPECT_NEAR(torque_at(c, 0.85), 0.0, 1e-9);
}

TEST(AssistStrategy, DelayedFeedbackMirrorsLegsWithDelay) {
  AssistConfig c;
  c.strategy = StrategyKind::kDelayedFeedback;
  c.torque_unit = TorqueUnit::kNm;
  c.delayed_feedback.gain = {10.0};
  c.delayed_feedback.delay_s = 0.1;
  AssistController ac(c, kMass, kDt);
  std::array<double, kSideCount> tau{};
  auto legs = walking_legs(0.0, 0.0);
  // Constant angles: right 20°, left -10°; after the ramp, τ_R = κ(sin 20° − sin −10°).
  legs[1].hip_flexion_rad = 20.0 * kRadPerDeg;
  legs[0].hip_flexion_rad = -10.0 * kRadPerDeg;
  for (int i = 0; i < 1000; ++i) ac.step(legs, true, tau);
  const double y = std::sin(20.0 * kRadPerDeg) - std::sin(-10.0 * kRadPerDeg);
  EXPECT_NEAR(tau[1], 10.0 * y, 1e-9);
  EXPECT_NEAR(tau[0], -10.0 * y, 1e-9);
  // A step in the angles shows up exactly delay_s later.
  legs[1].hip_flexion_rad = 0.0;
  legs[0].hip_flexion_rad = 0.0;
  const int delay_ticks = static_cast<int>(std::lround(0.1 / kDt));
  for (int i = 0; i < delay_ticks; ++i) {
    ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], 10.0 * y, 1e-9) << "tick " << i;
  }
  ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
}

TEST(AssistStrategy, S5_RampsInFromZero) {
  AssistConfig c;
  c.strategy = StrategyKind::kHesaPhase;
  c.torque_unit = TorqueUnit::kNm;
  c.hesa_phase.peak_torque = {10.0};
  c.ramp_in_s = 1.0;
  AssistController ac(c, kMass, kDt);
  std::array<double, kSideCount> tau{};
  const auto legs = walking_legs(0.6, 0.6);  // at the flexion peak
  ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 10.0 * kDt / 1.0, 1e-9);
  for (int i = 1; i < 250; ++i) ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 5.0, 1e-6);  // half-way at 0.5 s
  for (int i = 0; i < 300; ++i) ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 10.0, 1e-9);
  // Disabled: zero at once; re-enabled: ramps in from zero again.
  ac.step(legs, false, tau);
  EXPECT_EQ(tau[1], 0.0);
  ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 10.0 * kDt, 1e-9);
}

TEST(AssistStrategy, UnknownPhaseGivesZeroTorque) {
  for (auto kind : {StrategyKind::kHesaPhase, StrategyKind::kSplineProfile}) {
    AssistConfig c;
    c.strategy = kind;
    AssistController ac(c, kMass, kDt);
    std::array<double, kSideCount> tau{};
    auto legs = walking_legs(0.6, 0.05);
    for (int i = 0; i < 1000; ++i) ac.step(legs, true, tau);
    ASSERT_NE(tau[0], 0.0);
    legs[0].phase_valid = false;
    legs[1].phase_confidence = 0.1;  // below min_phase_confidence
    ac.step(legs, true, tau);
    EXPECT_EQ(tau[0], 0.0);
    EXPECT_EQ(tau[1], 0.0);
    legs[1].phase_confidence = 1.0;
    legs[1].walking = false;
    ac.step(legs, true, tau);
    EXPECT_EQ(tau[1], 0.0);
  }
}

TEST(AssistStrategy, S5_ParameterChangeTakesEffectAtStrideBoundary) {
  AssistConfig c;
  c.strategy = StrategyKind::kHesaPhase;
  c.torque_unit = TorqueUnit::kNm;
  c.hesa_phase.peak_torque = {4.0};
  AssistController ac(c, kMass, kDt);
  std::array<double, kSideCount> tau{};
  auto legs = walking_legs(0.6, 0.6);
  for (int i = 0; i < 1000; ++i) ac.step(legs, true, tau);
  ASSERT_NEAR(tau[1], 4.0, 1e-9);
  AssistConfig next = c;
  next.hesa_phase.peak_torque = {8.0};
  ac.request_parameters(next);
  for (int i = 0; i < 100; ++i) ac.step(legs, true, tau);
  EXPECT_NEAR(tau[1], 4.0, 1e-9) << "no change before the stride boundary";
  EXPECT_DOUBLE_EQ(ac.active(Side::kRight).hesa_phase.peak_torque.in_unit, 4.0);
  legs[1].heel_strike = true;  // right stride boundary only
  ac.step(legs, true, tau);
  legs[1].heel_strike = false;
  EXPECT_DOUBLE_EQ(ac.active(Side::kRight).hesa_phase.peak_torque.in_unit, 8.0);
  EXPECT_DOUBLE_EQ(ac.active(Side::kLeft).hesa_phase.peak_torque.in_unit, 4.0);
  EXPECT_NEAR(tau[1], 8.0 * kDt / c.ramp_in_s, 1e-9) << "ramps in again";
  EXPECT_NEAR(tau[0], 4.0, 1e-9);
}

// Every strategy that produces torque, set up so that its steady torque on the right leg is
// non-zero for walking_legs(0.6, 0.6) with constant angles (right 20°, left −10°), and a
// parameter set of twice that strength.
struct StrategyCase {
  const char* name;
  AssistConfig config;
  AssistConfig doubled;
};

std::vector<StrategyCase> torque_strategies() {
  std::vector<StrategyCase> cases;
  AssistConfig base;
  base.torque_unit = TorqueUnit::kNm;
  base.ramp_in_s = 1.0;
  {
    AssistConfig c = base;
    c.strategy = StrategyKind::kHesaPhase;
    c.hesa_phase.peak_torque = {4.0};
    AssistConfig d = c;
    d.hesa_phase.peak_torque = {8.0};
    cases.push_back({"hesa_phase", c, d});
  }
  {
    AssistConfig c = base;
    c.strategy = StrategyKind::kSplineProfile;
    c.spline_profile.flexion_peak_torque = {3.0};  // 0.6 is the flexion peak
    AssistConfig d = c;
    d.spline_profile.flexion_peak_torque = {6.0};
    cases.push_back({"spline_profile", c, d});
  }
  {
    AssistConfig c = base;
    c.strategy = StrategyKind::kDelayedFeedback;
    c.delayed_feedback.gain = {10.0};
    c.delayed_feedback.delay_s = 0.1;
    AssistConfig d = c;
    d.delayed_feedback.gain = {20.0};
    cases.push_back({"delayed_feedback", c, d});
  }
  {
    AssistConfig c = base;
    c.strategy = StrategyKind::kBench;
    c.bench_mode = true;
    c.bench.profile = BenchProfile::kConstant;
    c.bench.amplitude_nm = 1.0;
    AssistConfig d = c;
    d.bench.amplitude_nm = 2.0;
    cases.push_back({"bench", c, d});
  }
  return cases;
}

std::array<LegState, kSideCount> steady_legs() {
  auto legs = walking_legs(0.6, 0.6);
  legs[1].hip_flexion_rad = 20.0 * kRadPerDeg;
  legs[0].hip_flexion_rad = -10.0 * kRadPerDeg;
  return legs;
}

TEST(AssistStrategy, S5_EveryStrategyRampsInFromZeroAndOutAtOnceWhenDisabled) {
  for (const StrategyCase& k : torque_strategies()) {
    SCOPED_TRACE(k.name);
    const auto legs = steady_legs();
    // The steady torque, from a controller that has finished its ramp.
    AssistController ref(k.config, kMass, kDt);
    std::array<double, kSideCount> tau{};
    for (int i = 0; i < 1000; ++i) ref.step(legs, true, tau);
    const double steady = tau[1];
    ASSERT_NE(steady, 0.0);
    // A fresh controller, disabled long enough for the delayed-feedback history to fill, then
    // enabled: T/ramp_in_s of the steady torque on the first tick, half at 0.5 s, all at 1 s.
    AssistController ac(k.config, kMass, kDt);
    for (int i = 0; i < 200; ++i) {
      ac.step(legs, false, tau);
      ASSERT_EQ(tau[1], 0.0);
    }
    ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], steady * kDt / k.config.ramp_in_s, 1e-9);
    for (int i = 1; i < 250; ++i) ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], 0.5 * steady, 1e-6);
    for (int i = 0; i < 300; ++i) ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], steady, 1e-9);
    ac.step(legs, false, tau);
    EXPECT_EQ(tau[1], 0.0) << "disabled: zero at once";
    ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], steady * kDt / k.config.ramp_in_s, 1e-9) << "re-enabled: from zero";
  }
}

TEST(AssistStrategy, S5_EveryStrategyTakesNewParametersAtTheStrideBoundary) {
  for (const StrategyCase& k : torque_strategies()) {
    SCOPED_TRACE(k.name);
    auto legs = steady_legs();
    AssistController ac(k.config, kMass, kDt);
    std::array<double, kSideCount> tau{};
    for (int i = 0; i < 1000; ++i) ac.step(legs, true, tau);
    const std::array<double, kSideCount> steady = tau;
    ASSERT_NE(steady[1], 0.0);
    ac.request_parameters(k.doubled);
    for (int i = 0; i < 100; ++i) ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], steady[1], 1e-9) << "no change before the stride boundary";
    legs[1].heel_strike = true;  // right stride boundary only
    ac.step(legs, true, tau);
    legs[1].heel_strike = false;
    EXPECT_NEAR(tau[1], 2.0 * steady[1] * kDt / k.doubled.ramp_in_s, 1e-9)
        << "the new parameters, ramped in again from zero";
    EXPECT_NEAR(tau[0], steady[0], 1e-9) << "the left leg keeps its parameters";
    for (int i = 0; i < 600; ++i) ac.step(legs, true, tau);
    EXPECT_NEAR(tau[1], 2.0 * steady[1], 1e-9);
  }
}

TEST(AssistStrategy, BenchOnlyInBenchModeAndWithinItsLimit) {
  AssistConfig c;
  c.strategy = StrategyKind::kBench;
  c.bench.profile = BenchProfile::kConstant;
  c.bench.amplitude_nm = 4.5;
  c.bench.torque_max_nm = 2.0;
  EXPECT_FALSE(validate(c, 0.5).empty());
  EXPECT_EQ(torque_at(c, 0.3), 0.0);
  c.bench_mode = true;
  EXPECT_TRUE(validate(c, 0.5).empty());
  EXPECT_NEAR(torque_at(c, 0.3), 2.0, 1e-12);
  c.ramp_in_s = 0.6;
  EXPECT_FALSE(validate(c, 0.8).empty()) << "ramp shorter than the safety ramp";
}

TEST(AssistStrategy, NeverNonFinite) {
  AssistConfig c;
  c.strategy = StrategyKind::kDelayedFeedback;
  AssistController ac(c, kMass, kDt);
  std::array<double, kSideCount> tau{};
  auto legs = walking_legs(0.2, 0.7);
  legs[0].hip_flexion_rad = std::nan("");
  for (int i = 0; i < 500; ++i) {
    ac.step(legs, true, tau);
    ASSERT_TRUE(std::isfinite(tau[0]));
    ASSERT_TRUE(std::isfinite(tau[1]));
  }
}

}  // namespace
}  // namespace hesa::controller

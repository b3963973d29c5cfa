// The series trigonometry of the gait tick (common/series_trig.hpp) against long-double libm,
// over dense grids of its whole domain: each stays within its documented error bound.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/double_pair.hpp"
#include "common/series_trig.hpp"

namespace hesa {
namespace {

constexpr long double kTwoPiL = 2.0L * std::numbers::pi_v<long double>;

TEST(GaitSeriesTrig, SinCosSmallAngleWithinRoundingOverItsRange) {
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  constexpr int kSteps = 200000;
  for (int i = -kSteps; i <= kSteps; ++i) {
    const double a = kSmallAngleMaxRad * static_cast<double>(i) / kSteps;
    double s = 0.0;
    double c = 0.0;
    sin_cos_small_angle(a, s, c);
    const long double al = a;
    worst_sin = std::max(worst_sin, static_cast<double>(std::fabs(s - std::sin(al))));
    worst_cos = std::max(worst_cos, static_cast<double>(std::fabs(c - std::cos(al))));
  }
  // Values ≤ 1: one ulp of 1 is 2.2e-16.
  EXPECT_LE(worst_sin, 1.1e-16);
  EXPECT_LE(worst_cos, 1.1e-16);
  double s = 1.0;
  double c = 0.0;
  sin_cos_small_angle(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(GaitSeriesTrig, SinCosTinyAngleWithinRoundingOverItsRange) {
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  constexpr int kSteps = 200000;
  for (int i = -kSteps; i <= kSteps; ++i) {
    const double a = kTinyAngleMaxRad * static_cast<double>(i) / kSteps;
    double s = 0.0;
    double c = 0.0;
    sin_cos_tiny_angle(a, s, c);
    const long double al = a;
    worst_sin = std::max(worst_sin, static_cast<double>(std::fabs(s - std::sin(al))));
    worst_cos = std::max(worst_cos, static_cast<double>(std::fabs(c - std::cos(al))));
  }
  EXPECT_LE(worst_sin, 1.1e-16);
  EXPECT_LE(worst_cos, 1.1e-16);
}

// The rotation series on packed pairs (the oscillator's harmonics two at a time): within the
// same bounds; every lane of a pair equal to the scalar evaluation; exactly sin 0 = 0,
// cos 0 = 1 (the oscillator's unused lanes rely on a rotation by 0 being exact).
template <class F>
void check_on_pairs(double max_angle, F sin_cos) {
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  std::size_t lanes_differing = 0;
  constexpr int kSteps = 200000;
  for (int i = -kSteps; i <= kSteps; ++i) {
    const double a = max_angle * static_cast<double>(i) / kSteps;
    double s = 0.0;
    double c = 0.0;
    sin_cos(a, s, c);
    const long double al = a;
    worst_sin = std::max(worst_sin, static_cast<double>(std::fabs(s - std::sin(al))));
    worst_cos = std::max(worst_cos, static_cast<double>(std::fabs(c - std::cos(al))));
    const DoublePair pair = {a, -0.5 * a};
    DoublePair sp;
    DoublePair cp;
    sin_cos(pair, sp, cp);
    double s1 = 0.0;
    double c1 = 0.0;
    sin_cos(-0.5 * a, s1, c1);
    if (sp[0] != s || cp[0] != c || sp[1] != s1 || cp[1] != c1) ++lanes_differing;
  }
  EXPECT_LE(worst_sin, 1.1e-16);
  EXPECT_LE(worst_cos, 1.1e-16);
  EXPECT_EQ(lanes_differing, 0u);
  double s = 1.0;
  double c = 0.0;
  sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(GaitSeriesTrig, SinCosOnPackedPairsEqualScalarPerLane) {
  check_on_pairs(kTinyAngleMaxRad,
                 [](const auto& a, auto& s, auto& c) { sin_cos_tiny_angle(a, s, c); });
  check_on_pairs(kSmallAngleMaxRad,
                 [](const auto& a, auto& s, auto& c) { sin_cos_small_angle(a, s, c); });
}

TEST(GaitSeriesTrig, AtanSmallWithinRoundingOverItsRange) {
  double worst_relative = 0.0;
  constexpr int kSteps = 200000;
  for (int i = -kSteps; i <= kSteps; ++i) {
    if (i == 0) continue;
    const double r = kAtanSmallMax * static_cast<double>(i) / kSteps;
    const long double reference = std::atan(static_cast<long double>(r));
    worst_relative = std::max(
        worst_relative, static_cast<double>(std::fabs((atan_small(r) - reference) / reference)));
  }
  EXPECT_LE(worst_relative, 2.5e-16);
  EXPECT_EQ(atan_small(0.0), 0.0);
}

TEST(GaitSeriesTrig, SinCyclesMatchesSinOfTwoPiXOverSeveralCycles) {
  double worst = 0.0;
  constexpr int kSteps = 400000;
  for (int i = -kSteps; i <= kSteps; ++i) {
    const double x = 2.5 * static_cast<double>(i) / kSteps;  // covers every reduction branch
    const long double reference = std::sin(kTwoPiL * static_cast<long double>(x));
    worst = std::max(worst, static_cast<double>(std::fabs(sin_cycles(x) - reference)));
  }
  EXPECT_LE(worst, 3.0e-16);
  // The quarter points exactly, and odd symmetry.
  EXPECT_EQ(sin_cycles(0.0), 0.0);
  EXPECT_EQ(sin_cycles(0.25), 1.0);
  EXPECT_EQ(sin_cycles(0.5), 0.0);
  EXPECT_EQ(sin_cycles(-0.25), -1.0);
  EXPECT_EQ(sin_cycles(0.75), -1.0);
  EXPECT_EQ(sin_cycles(-0.3), -sin_cycles(0.3));
  // Far from the fast range (the round() reduction).
  EXPECT_NEAR(sin_cycles(1000.1), std::sin(0.2 * std::numbers::pi), 1e-12);
  EXPECT_TRUE(std::isnan(sin_cycles(std::nan(""))));
}

}  // namespace
}  // namespace hesa

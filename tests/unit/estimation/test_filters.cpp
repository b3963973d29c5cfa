#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/units.hpp"
#include "estimation/biquad.hpp"
#include "estimation/imu_filters.hpp"

namespace hesa::estimation {
namespace {

double steady_gain(const BiquadCoefficients& c, double f_hz, double rate_hz) {
  Biquad b(c);
  double peak = 0.0;
  const int n = static_cast<int>(rate_hz * 20.0 / f_hz) + 4000;
  for (int k = 0; k < n; ++k) {
    const double y = b.step(std::sin(2.0 * kPi * f_hz * k / rate_hz));
    if (k > n / 2) peak = std::max(peak, std::abs(y));
  }
  return peak;
}

TEST(Biquad, ButterworthLowPassMagnitudeMatchesClosedForm) {
  const double rate = 1000.0, fc = 20.0;
  const auto c = design_lowpass(fc, rate);
  EXPECT_NEAR((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2), 1.0, 1e-12);  // unit DC gain
  EXPECT_NEAR(steady_gain(c, fc, rate), std::sqrt(0.5), 0.01);           // −3 dB at cut-off
  // Well below and above the bilinear warping: |H| = 1/sqrt(1 + (f/fc)^4).
  EXPECT_NEAR(steady_gain(c, 5.0, rate), 1.0 / std::sqrt(1.0 + std::pow(5.0 / fc, 4)), 0.01);
  EXPECT_NEAR(steady_gain(c, 80.0, rate), 1.0 / std::sqrt(1.0 + std::pow(80.0 / fc, 4)), 0.01);
}

TEST(Biquad, HighPassBlocksDc) {
  Biquad b(design_highpass(1.0, 200.0));
  double y = 0.0;
  for (int k = 0; k < 5000; ++k) y = b.step(3.0);
  EXPECT_NEAR(y, 0.0, 1e-6);
}

TEST(Biquad, CutoffAtOrAboveNyquistIsRefused) {
  EXPECT_THROW(design_lowpass(50.0, 100.0), std::invalid_argument);
  EXPECT_THROW(design_lowpass(0.0, 100.0), std::invalid_argument);
  ImuFiltersConfig c;
  c.sample_rate_hz = 100.0;
  c.gyro_cutoff_hz = 60.0;
  EXPECT_THROW(ImuFilters{c}, std::invalid_argument);
  c.gyro_lowpass_enabled = false;  // a switched-off stage is not designed
  EXPECT_NO_THROW(ImuFilters{c});
}

TEST(ImuFilters, PrimedWithoutTransientAndSwitchable) {
  ImuFiltersConfig c;
  ImuFilters f(c);
  ImuSi x;
  x.accel_m_s2 = Vec3(0.0, 0.0, 9.81);
  x.gyro_rad_s = Vec3(0.5, 0.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    ImuSi y = x;
    f.update(y);
    EXPECT_NEAR((y.accel_m_s2 - x.accel_m_s2).norm(), 0.0, 1e-9);
    EXPECT_NEAR((y.gyro_rad_s - x.gyro_rad_s).norm(), 0.0, 1e-9);
  }
  c.accel_lowpass_enabled = false;
  c.gyro_lowpass_enabled = false;
  c.gyro_threshold_enabled = true;
  ImuFilters t(c);
  ImuSi y;
  y.accel_m_s2 = Vec3(1.0, -50.0, 3.0);
  y.gyro_rad_s = Vec3(0.005, -0.005, 0.02);
  t.update(y);
  EXPECT_EQ(y.accel_m_s2, Vec3(1.0, -50.0, 3.0));   // low-pass off: unchanged
  EXPECT_EQ(y.gyro_rad_s, Vec3(0.0, 0.0, 0.02));    // below 0.5 °/s → 0
}

}  // namespace
}  // namespace hesa::estimation

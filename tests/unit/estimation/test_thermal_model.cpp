#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <vector>

#include "estimation/thermal_model.hpp"

namespace hesa::estimation {
namespace {

std::vector<ThermalPoint> ramp(const ChipThermalCoefficients& truth, double ref, double noise,
                               const Vec3& gravity) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<ThermalPoint> pts;
  for (int k = 0; k < 20000; ++k) {
    ThermalPoint p;
    p.temperature_c = 22.0 + 20.0 * k / 20000.0;  // 22 → 42 °C
    const double t = p.temperature_c - ref;
    for (int i = 0; i < 3; ++i) {
      p.accel_m_s2[i] = gravity[i] + truth.channels[static_cast<std::size_t>(i)].evaluate(t) + n(rng);
      p.gyro_rad_s[i] = truth.channels[static_cast<std::size_t>(3 + i)].evaluate(t) + n(rng) * 0.01;
    }
    pts.push_back(p);
  }
  return pts;
}

TEST(ThermalModel, FitRecoversCubicAndReportsResiduals) {
  ChipThermalCoefficients truth;
  for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
    const double s = ch < 3 ? 1.0 : 0.01;
    truth.channels[ch].c = {s * 1e-5 * (1.0 + static_cast<double>(ch)), -s * 2e-4, s * 0.01 * (ch % 2 ? 1 : -1),
                            ch < 3 ? 0.0 : 0.02};
  }
  const Vec3 gravity(0.3, -0.2, 9.8);
  const auto pts = ramp(truth, 30.0, 0.02, gravity);
  const auto fit = fit_chip_thermal(pts, 30.0);
  EXPECT_EQ(fit.sample_count, pts.size());
  EXPECT_NEAR(fit.coefficients.temperature_min_c, 22.0, 1e-9);
  EXPECT_NEAR(fit.coefficients.temperature_max_c, 42.0, 2e-3);
  for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
    const double noise = ch < 3 ? 0.02 : 0.0002;
    // Residual equals the injected white noise (two-sided: a fit cannot beat the noise).
    EXPECT_NEAR(fit.channels[ch].rms_residual, noise, 0.05 * noise) << kChannelNames[ch];
    EXPECT_GT(fit.channels[ch].max_abs_residual, 2.0 * noise);
    // The temperature-dependent part matches over the range.
    for (double temp : {22.0, 30.0, 37.0, 42.0}) {
      const double t = temp - 30.0;
      // Accelerometers: only the temperature-dependent part (C4 is not separable from gravity).
      const double want = truth.channels[ch].evaluate(t) - (ch < 3 ? truth.channels[ch].c[3] : 0.0);
      EXPECT_NEAR(fit.coefficients.channels[ch].evaluate(t), want, 10.0 * noise / 30.0)
          << kChannelNames[ch] << " at " << temp;
    }
  }
  // Accelerometer C4 is left to the standing calibration.
  EXPECT_EQ(fit.coefficients.channels[0].c[3], 0.0);
  EXPECT_NEAR(fit.coefficients.channels[3].c[3], 0.02, 1e-4);
}

// The slow residual: white noise gives block means of rms / sqrt(block); a first-order Markov
// drift (50 s correlation at 200 Hz, as the generator's accel z) does not average out and is
// reported far above it, while the plain residual rms barely changes.
TEST(ThermalModel, SlowResidualSeparatesDriftFromWhiteNoise) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double phi = std::exp(-1.0 / (200.0 * 50.0));
  const double drift_std = 0.03, white_std = 0.15;
  double drift = 0.0;
  std::vector<ThermalPoint> pts;
  for (int k = 0; k < 240000; ++k) {  // 20 min at 200 Hz, 22 -> 46 degC
    ThermalPoint p;
    p.temperature_c = 22.0 + 24.0 * k / 240000.0;
    drift = phi * drift + drift_std * std::sqrt(1.0 - phi * phi) * n01(rng);
    p.accel_m_s2 = Vec3(white_std * n01(rng) + drift, white_std * n01(rng), 0.0);
    p.gyro_rad_s = Vec3::Zero();
    pts.push_back(p);
  }
  const auto fit = fit_chip_thermal(pts, 25.0);
  const auto& drifting = fit.channels[0];
  const auto& white = fit.channels[1];
  EXPECT_NEAR(white.slow_residual_white, white_std / std::sqrt(2400.0), 0.02 * white_std / 49.0);
  EXPECT_GT(white.slow_residual_rms, 0.8 * white.slow_residual_white);
  EXPECT_LT(white.slow_residual_rms, 1.2 * white.slow_residual_white);
  // The drift: about its own std less what the cubic absorbed, ~5x the white-noise value.
  EXPECT_GT(drifting.slow_residual_rms, 3.0 * drifting.slow_residual_white);
  EXPECT_LT(drifting.slow_residual_rms, drift_std);
  EXPECT_LT(drifting.rms_residual, 1.05 * std::hypot(white_std, drift_std));
  // A channel without any noise: both 0 (exact cubic).
  EXPECT_LT(fit.channels[2].slow_residual_rms, 1e-12);
}

TEST(ThermalModel, CompensationRemovesTheDriftAndHoldsOutsideTheRange) {
  ThermalModelConfig cfg;
  cfg.enabled = true;
  cfg.reference_temperature_c = 25.0;
  cfg.chips[1].temperature_min_c = 20.0;
  cfg.chips[1].temperature_max_c = 40.0;
  cfg.chips[1].channels[4].c = {0.0, 0.0, 0.001, 0.005};  // gyro y: 5 mrad/s + 1 mrad/s/°C
  const ThermalModel m(cfg);
  ImuSi x;
  x.gyro_rad_s = Vec3(0.0, 0.005 + 0.001 * 10.0, 0.0);
  x.temperature_c = 35.0;
  m.compensate(1, x);
  EXPECT_NEAR(x.gyro_rad_s.y(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.offset(1, 4, 60.0), m.offset(1, 4, 40.0));  // held at the edge
  EXPECT_EQ(m.offset(0, 4, 35.0), 0.0);                         // chip 1 untouched
  cfg.enabled = false;
  EXPECT_EQ(ThermalModel(cfg).offset(1, 4, 35.0), 0.0);
}

TEST(ThermalModel, FitRefusesANarrowRampOrTooFewSamples) {
  std::vector<ThermalPoint> pts(500);
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].temperature_c = 25.0 + 0.001 * static_cast<double>(i);
  EXPECT_THROW(fit_chip_thermal(pts, 25.0), std::invalid_argument);
  pts.resize(50);
  EXPECT_THROW(fit_chip_thermal(pts, 25.0), std::invalid_argument);
}

TEST(ThermalModel, YamlCarriesEveryCoefficientAtFullPrecision) {
  ThermalModelConfig cfg;
  cfg.enabled = true;
  cfg.chips[0].channels[5].c = {1.25e-7, -3.5e-5, 0.000123456789012345, 0.0};
  const std::string y = emit_thermal_yaml(cfg, nullptr, 2, "");
  EXPECT_NE(y.find("thermal:\n  enabled: true\n"), std::string::npos);
  const auto at = y.find("    gyro_z_c3: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::strtod(y.c_str() + at + 15, nullptr), 0.000123456789012345);  // round-trips
  EXPECT_NE(y.find("  chip2:\n"), std::string::npos);
  // Every key the schema declares appears in the file.
  schema::Section root("thermal", "");
  ThermalModelConfig target;
  describe(root, target);
  for (const auto& sec : root.sections()) {
    for (const auto& f : sec.fields()) EXPECT_NE(y.find("    " + f.key + ": "), std::string::npos) << f.key;
  }
}

}  // namespace
}  // namespace hesa::estimation

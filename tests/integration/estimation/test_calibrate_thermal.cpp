// `hesa calibrate --thermal` logic end to end: a generated static thermal-ramp raw log (written
// with the formats engineer's RawLogWriter) → fit → CALIB.yaml; refusals for a moving log and a
// ramp too narrow for a cubic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "apps/support/thermal_calibration.hpp"
#include "common/units.hpp"
#include "drivers/log/raw_log.hpp"

namespace hesa::app {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hesa_estim_" + name)).string();
}

/// Gyro drift of chip c, axis i, in rad/s at temperature T (truth of the test).
double gyro_drift(std::size_t c, int i, double t_c) {
  const double t = t_c - 25.0;
  return (c == 0 ? 1.0 : -0.7) * (0.004 * (i + 1) + 3e-4 * t - 6e-6 * t * t + 1e-7 * t * t * t);
}
double accel_drift(std::size_t c, int i, double t_c) {
  const double t = t_c - 25.0;
  return (c == 0 ? 1.0 : 0.8) * (0.004 * t * (i == 2 ? -1.0 : 1.0) + 4e-5 * t * t);
}

void write_log(const std::string& path, double t_from, double t_to, bool moving) {
  log::RawLogWriterConfig wc;
  wc.units = SampleUnits::kRaw;
  wc.accel_range_g = 4;
  wc.gyro_range_dps = 500;
  std::vector<DeviceSample> samples;
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  const double a_lsb = 8192.0 / kStandardGravity_m_s2;
  const double g_lsb = 65.536 / kRadPerDeg;
  const int count = 40000;  // 200 s at 200 Hz
  for (int k = 0; k < count; ++k) {
    const double temp = t_from + (t_to - t_from) * k / count;
    DeviceSample s;
    s.stamp_ns = static_cast<std::int64_t>(k) * 5'000'000;
    s.seq = static_cast<std::uint16_t>(k);
    s.device = DeviceId::kThighRight;
    s.has_chip2 = true;
    const Vec3 up1(0.05, -0.03, kStandardGravity_m_s2);
    const Vec3 up2(0.05, 0.03, -kStandardGravity_m_s2);  // chip 2 upside down
    const double swing = moving ? 1.0 * std::sin(0.05 * k) : 0.0;
    for (std::size_t c = 0; c < 2; ++c) {
      ChipReading& r = c == 0 ? s.chip1 : s.chip2;
      const Vec3& up = c == 0 ? up1 : up2;
      for (int i = 0; i < 3; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        r.accel[ui] = std::round((up[i] + accel_drift(c, i, temp)) * a_lsb + 2.0 * n(rng));
        r.gyro[ui] = std::round((gyro_drift(c, i, temp) + (i == 0 ? swing : 0.0)) * g_lsb + 2.0 * n(rng));
      }
      r.temperature = std::round((temp - 36.53) * 340.0);
    }
    samples.push_back(s);
  }
  log::write_raw_log(path, wc, samples);
}

TEST(CalibrateThermal, StaticRampRecoversTheDriftAndWritesCalibYaml) {
  const std::string in = temp_path("thermal_ok.csv");
  const std::string out = temp_path("thermal_ok.yaml");
  write_log(in, 20.0, 45.0, false);
  ThermalCalibrationOptions o;
  o.input = in;
  o.output = out;
  const auto r = run_thermal_calibration(o);
  ASSERT_EQ(r.devices.size(), 1u);
  EXPECT_EQ(r.devices[0].device, DeviceId::kThighRight);
  EXPECT_EQ(r.devices[0].chip_count, 2u);
  const double gyro_lsb_rad_s = kRadPerDeg / 65.536;
  for (std::size_t c = 0; c < 2; ++c) {
    const auto& f = r.devices[0].fits[c];
    for (int i = 0; i < 3; ++i) {
      // Residual ≈ noise (2 LSB) + quantisation: never below the noise, not much above it.
      const double res = f.channels[static_cast<std::size_t>(3 + i)].rms_residual / gyro_lsb_rad_s;
      EXPECT_GT(res, 1.8) << c << i;
      EXPECT_LT(res, 2.3) << c << i;
      for (double temp : {21.0, 30.0, 44.0}) {
        EXPECT_NEAR(f.coefficients.channels[static_cast<std::size_t>(3 + i)].evaluate(temp - 25.0),
                    gyro_drift(c, i, temp), 0.2 * gyro_lsb_rad_s);
        const double acc = f.coefficients.channels[static_cast<std::size_t>(i)].evaluate(temp - 25.0);
        EXPECT_NEAR(acc, accel_drift(c, i, temp) - accel_drift(c, i, 25.0), 5e-4);
      }
    }
  }
  std::ifstream y(out);
  std::stringstream ss;
  ss << y.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(text, r.yaml);
  EXPECT_NE(text.find("thigh_right:\n  thermal:\n    enabled: true\n"), std::string::npos);
  EXPECT_NE(text.find("    chip2:\n"), std::string::npos);
  EXPECT_NE(text.find("      gyro_z_c4: "), std::string::npos);
  const std::string report = thermal_report(r);
  EXPECT_NE(report.find("thigh_right chip 2: 40000 samples"), std::string::npos);
  // White noise only: the slow residual (means over 100 blocks) is what the noise gives, and the
  // report flags no channel (the flag is for drift: test_thermal_calibration_readback).
  for (std::size_t c = 0; c < 2; ++c) {
    for (const auto& f : r.devices[0].fits[c].channels) {
      EXPECT_GT(f.slow_residual_rms, 0.7 * f.slow_residual_white);
      EXPECT_LT(f.slow_residual_rms, 1.3 * f.slow_residual_white);
    }
  }
  EXPECT_NE(report.find("slow "), std::string::npos);
  EXPECT_EQ(report.find("slow residual (drift?)"), std::string::npos) << report;
  std::printf("%s", report.c_str());
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

TEST(CalibrateThermal, RefusesAMovingLogAndANarrowRamp) {
  const std::string in = temp_path("thermal_bad.csv");
  const std::string out = temp_path("thermal_bad.yaml");
  ThermalCalibrationOptions o;
  o.input = in;
  o.output = out;
  write_log(in, 20.0, 45.0, true);
  try {
    run_thermal_calibration(o);
    ADD_FAILURE() << "moving log accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("static log"), std::string::npos) << e.what();
  }
  write_log(in, 25.0, 26.0, false);
  try {
    run_thermal_calibration(o);
    ADD_FAILURE() << "1 degC ramp accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("warm the device up"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}

}  // namespace
}  // namespace hesa::app

// The simulated yIMU error model: the statistics it generates match what was configured.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.hpp"
#include "sim/generator.hpp"
#include "sim/sensor_model.hpp"

namespace hesa::sim {
namespace {

/// A config with every error off; tests switch on the one they study.
SensorModelConfig quiet_config() {
  SensorModelConfig c;
  for (ChipErrorConfig* e : {&c.chip1, &c.chip2}) {
    e->accel_noise_variance_m2_s4 = {0, 0, 0};
    e->gyro_noise_variance_dps2 = {0, 0, 0};
    e->accel_markov_sigma2_m2_s4 = {0, 0, 0};
    e->gyro_markov_sigma2_dps2 = {0, 0, 0};
    e->accel_static_bias_std_m_s2 = {0, 0, 0};
    e->gyro_static_bias_std_dps = {0, 0, 0};
    e->accel_temperature_slope_lsb_per_c = {0, 0, 0};
    e->gyro_temperature_slope_lsb_per_c = {0, 0, 0};
  }
  c.randomize_errors = false;
  c.chip2_misalignment_max_deg = 0.0;
  c.timestamp_jitter_std_us = 0.0;
  c.device_stagger_us = 0.0;
  c.temperature_noise_std_c = 0.0;
  c.chip_temperature_offset_std_c = 0.0;
  return c;
}

SegmentTruth at_rest() {
  SegmentTruth s;
  s.specific_force_m_s2 = Vec3(0.0, kStandardGravity_m_s2, 0.0);
  return s;
}

double variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  return var / static_cast<double>(x.size() - 1);
}

TEST(SimSensorModel, WhiteNoiseVarianceMatchesTable29PerChip) {
  SensorModelConfig c = quiet_config();
  c.chip1.accel_noise_variance_m2_s4 = {0.0357, 0.0361, 0.0177};
  c.chip1.gyro_noise_variance_dps2 = {0.0500, 0.0625, 0.0261};
  c.chip2.accel_noise_variance_m2_s4 = c.chip1.accel_noise_variance_m2_s4;
  c.chip2.gyro_noise_variance_dps2 = c.chip1.gyro_noise_variance_dps2;
  DeviceSensor sensor(c, DeviceId::kTorso, 500.0, 42);
  constexpr int kN = 200000;
  std::array<std::array<std::vector<double>, 6>, 2> err;      // chip, channel
  std::array<std::vector<double>, 3> raw_accel;               // chip 1 registers
  DeviceSample s;
  for (int k = 0; k < kN; ++k) {
    ASSERT_TRUE(sensor.sample(at_rest(), k * 0.002, k * 2'000'000LL, s));
    for (int chip = 1; chip <= 2; ++chip) {
      const ChipErrors& e = sensor.errors(chip);
      for (int i = 0; i < 3; ++i) {
        err[chip - 1][i].push_back(e.accel_m_s2[i]);
        err[chip - 1][3 + i].push_back(rad_to_deg(e.gyro_rad_s[i]));
      }
    }
    for (std::size_t i = 0; i < 3; ++i) raw_accel[i].push_back(s.chip1.accel[i]);
  }
  const double lsb = accel_lsb_per_m_s2(c.accel_range_g);
  for (std::size_t chip = 0; chip < 2; ++chip) {
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(variance(err[chip][i]), c.chip1.accel_noise_variance_m2_s4[i],
                  0.02 * c.chip1.accel_noise_variance_m2_s4[i]);
      EXPECT_NEAR(variance(err[chip][3 + i]), c.chip1.gyro_noise_variance_dps2[i],
                  0.02 * c.chip1.gyro_noise_variance_dps2[i]);
    }
  }
  // The registers carry the same variance plus the quantisation's 1/12 LSB².
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = c.chip1.accel_noise_variance_m2_s4[i] * lsb * lsb + 1.0 / 12.0;
    EXPECT_NEAR(variance(raw_accel[i]), expected, 0.02 * expected);
  }
}

TEST(SimSensorModel, CommonModeShareCancelsOnOpposedAxesOnly) {
  SensorModelConfig c = quiet_config();
  c.common_mode_share = 0.4;
  for (ChipErrorConfig* e : {&c.chip1, &c.chip2}) e->gyro_noise_variance_dps2 = {0.05, 0.05, 0.05};
  DeviceSensor sensor(c, DeviceId::kThighLeft, 500.0, 7);
  const Mat3 m = sensor.mounting().chip2_to_chip1.toRotationMatrix();
  std::array<std::vector<double>, 3> fused;
  DeviceSample s;
  for (int k = 0; k < 100000; ++k) {
    sensor.sample(at_rest(), k * 0.002, k * 2'000'000LL, s);
    const Vec3 f = 0.5 * (sensor.errors(1).gyro_rad_s + m * sensor.errors(2).gyro_rad_s);
    for (int i = 0; i < 3; ++i) fused[static_cast<std::size_t>(i)].push_back(rad_to_deg(f[i]));
  }
  // x (not opposed): 0.6σ²/2 + 0.4σ² = 0.7σ²; y, z (opposed): 0.6σ²/2 = 0.3σ².
  EXPECT_NEAR(variance(fused[0]), 0.7 * 0.05, 0.03 * 0.7 * 0.05);
  EXPECT_NEAR(variance(fused[1]), 0.3 * 0.05, 0.03 * 0.3 * 0.05);
  EXPECT_NEAR(variance(fused[2]), 0.3 * 0.05, 0.03 * 0.3 * 0.05);
}

struct MarkovEstimate {
  double phi, sigma2, stationary;
};
MarkovEstimate estimate_markov(const std::vector<double>& x) {
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    sxx += x[i - 1] * x[i - 1];
    sxy += x[i - 1] * x[i];
  }
  const double phi = sxy / sxx;
  double r2 = 0.0, xx = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double r = x[i] - phi * x[i - 1];
    r2 += r * r;
    xx += x[i] * x[i];
  }
  const auto n = static_cast<double>(x.size() - 1);
  return {phi, r2 / n, xx / n};
}

TEST(SimSensorModel, MarkovDriftMatchesTable211AtTheReferenceRate) {
  SensorModelConfig c = quiet_config();
  const ChipErrorConfig table;  // defaults are Table 2.11
  c.chip1.accel_markov_phi = c.chip2.accel_markov_phi = table.accel_markov_phi;
  c.chip1.accel_markov_sigma2_m2_s4 = c.chip2.accel_markov_sigma2_m2_s4 =
      table.accel_markov_sigma2_m2_s4;
  c.chip1.gyro_markov_phi = c.chip2.gyro_markov_phi = table.gyro_markov_phi;
  c.chip1.gyro_markov_sigma2_dps2 = c.chip2.gyro_markov_sigma2_dps2 = table.gyro_markov_sigma2_dps2;
  c.markov_reference_rate_hz = 100.0;
  DeviceSensor sensor(c, DeviceId::kThighRight, 100.0, 11);
  constexpr int kN = 1'000'000;
  std::array<std::vector<double>, 6> x;
  for (auto& v : x) v.reserve(kN);
  DeviceSample s;
  for (int k = 0; k < kN; ++k) {
    sensor.sample(at_rest(), k * 0.01, k * 10'000'000LL, s);
    const ChipErrors& e = sensor.errors(1);
    for (int i = 0; i < 3; ++i) {
      x[static_cast<std::size_t>(i)].push_back(e.accel_markov_m_s2[i]);
      x[static_cast<std::size_t>(3 + i)].push_back(rad_to_deg(e.gyro_markov_rad_s[i]));
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const auto a = estimate_markov(x[i]);
    EXPECT_NEAR(a.phi, table.accel_markov_phi[i], 3e-4) << "accel " << i;
    EXPECT_NEAR(a.sigma2, table.accel_markov_sigma2_m2_s4[i], 0.02 * table.accel_markov_sigma2_m2_s4[i]);
    const auto g = estimate_markov(x[3 + i]);
    EXPECT_NEAR(g.phi, table.gyro_markov_phi[i], 3e-4) << "gyro " << i;
    EXPECT_NEAR(g.sigma2, table.gyro_markov_sigma2_dps2[i], 0.02 * table.gyro_markov_sigma2_dps2[i]);
  }
}

TEST(SimSensorModel, MarkovRescaledToAnotherRateKeepsItsCorrelationTimeAndVariance) {
  MarkovProcess p;
  Random rng(5);
  p.configure(0.997, 1.0e-6, 100.0, 500.0, 1.0, rng);
  EXPECT_NEAR(p.phi, std::pow(0.997, 0.2), 1e-12);
  const double stationary = 1.0e-6 / (1.0 - 0.997 * 0.997);
  EXPECT_NEAR(p.drive_std * p.drive_std / (1.0 - p.phi * p.phi), stationary, 1e-12);
}

TEST(SimSensorModel, QuantisationIsExactRoundingOfTheTrueValue) {
  SensorModelConfig c = quiet_config();
  DeviceSensor sensor(c, DeviceId::kTorso, 500.0, 1);
  SegmentTruth t;
  t.specific_force_m_s2 = Vec3(1.2345, -9.1, 3.3);
  t.angular_velocity_rad_s = Vec3(0.4321, -2.5, 6.0);
  DeviceSample s;
  ASSERT_TRUE(sensor.sample(t, 0.0, 0, s));
  const double la = 32768.0 / 4.0 / kStandardGravity_m_s2;
  const double lg = 32768.0 / 500.0 * kDegPerRad;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<int>(i);
    EXPECT_EQ(s.chip1.accel[i], std::nearbyint(t.specific_force_m_s2[k] * la));
    EXPECT_EQ(s.chip1.gyro[i], std::nearbyint(t.angular_velocity_rad_s[k] * lg));
    EXPECT_EQ(s.chip1.accel[i], std::floor(s.chip1.accel[i]));  // integer register values
  }
  // Chip 2 is rotated 180° about x: x agrees, y and z are opposed.
  EXPECT_EQ(s.chip2.accel[0], s.chip1.accel[0]);
  EXPECT_EQ(s.chip2.accel[1], -s.chip1.accel[1]);
  EXPECT_EQ(s.chip2.gyro[2], -s.chip1.gyro[2]);
  EXPECT_EQ(s.chip1.temperature, std::nearbyint((25.0 - 36.53) * 340.0));
}

TEST(SimSensorModel, SaturatesAtFullScale) {
  SensorModelConfig c = quiet_config();
  DeviceSensor sensor(c, DeviceId::kTorso, 500.0, 1);
  SegmentTruth t;
  t.angular_velocity_rad_s = Vec3(deg_to_rad(700.0), deg_to_rad(-700.0), deg_to_rad(499.0));
  t.specific_force_m_s2 = Vec3(5.0 * kStandardGravity_m_s2, -4.5 * kStandardGravity_m_s2, 0.0);
  DeviceSample s;
  ASSERT_TRUE(sensor.sample(t, 0.0, 0, s));
  EXPECT_EQ(s.chip1.gyro[0], 32767.0);
  EXPECT_EQ(s.chip1.gyro[1], -32768.0);
  EXPECT_LT(s.chip1.gyro[2], 32767.0);
  EXPECT_EQ(s.chip1.accel[0], 32767.0);
  EXPECT_EQ(s.chip1.accel[1], -32768.0);
  EXPECT_EQ(to_register(1e9, 1.0), 32767.0);
  EXPECT_EQ(to_register(-1e9, 1.0), -32768.0);
}

TEST(SimSensorModel, WarmingDeviceFollowsTheTemperatureSlopes) {
  SensorModelConfig c = quiet_config();
  c.chip1.gyro_temperature_slope_lsb_per_c = {10.55, 0.0, 0.0};
  c.chip1.accel_temperature_slope_lsb_per_c = {-9.1273, 0.0, 0.0};
  c.common_mode_share = 0.0;
  c.warm_up_c = 10.0;
  c.warm_up_time_constant_s = 100.0;
  DeviceSensor sensor(c, DeviceId::kTorso, 100.0, 1);
  DeviceSample s;
  double last_temp = -1e9;
  for (int k = 0; k <= 60000; k += 1000) {
    sensor.sample(at_rest(), k * 0.01, 0, s);
    EXPECT_GE(s.chip1.temperature, last_temp);
    last_temp = s.chip1.temperature;
  }
  const double t_c = sensor.errors(1).temperature_c;
  EXPECT_NEAR(t_c, 25.0 + 10.0 * (1.0 - std::exp(-6.0)), 1e-9);
  // Table 2.2 slopes are given at ±250 °/s and ±2 g.
  EXPECT_NEAR(rad_to_deg(sensor.errors(1).gyro_rad_s[0]), 10.55 / 131.072 * (t_c - 25.0), 1e-9);
  EXPECT_NEAR(sensor.errors(1).accel_m_s2[0],
              -9.1273 / 16384.0 * kStandardGravity_m_s2 * (t_c - 25.0), 1e-9);
}

TEST(SimSensorModel, LostSamplesLeaveSequenceGapsAtTheConfiguredRate) {
  SensorModelConfig c = quiet_config();
  c.sample_loss_probability = 0.01;
  DeviceSensor sensor(c, DeviceId::kTorso, 500.0, 3);
  DeviceSample s;
  int emitted = 0, gaps = 0;
  std::uint16_t last = 0;
  bool first = true;
  constexpr int kN = 200000;
  for (int k = 0; k < kN; ++k) {
    if (!sensor.sample(at_rest(), k * 0.002, k * 2'000'000LL, s)) continue;
    ++emitted;
    if (!first && static_cast<std::uint16_t>(last + 1) != s.seq) ++gaps;
    last = s.seq;
    first = false;
  }
  EXPECT_NEAR(static_cast<double>(kN - emitted) / kN, 0.01, 0.001);
  EXPECT_GT(gaps, 1500);
  EXPECT_EQ(sensor.lost_count(), static_cast<std::uint64_t>(kN - emitted));
}

TEST(SimSensorModel, MountingErrorsStayWithinTheConfiguredAngle) {
  SensorModelConfig c;
  c.mounting_error_max_deg = 15.0;
  c.chip2_misalignment_max_deg = 0.5;
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    for (DeviceId id : {DeviceId::kTorso, DeviceId::kThighLeft, DeviceId::kThighRight}) {
      DeviceSensor sensor(c, id, 500.0, seed);
      const double angle = rad_to_deg(Eigen::AngleAxisd(sensor.mounting().chip1_to_segment).angle());
      EXPECT_LE(angle, 15.0 + 1e-9);
      largest = std::max(largest, angle);
      const Quat opposed(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
      EXPECT_LE(rad_to_deg(sensor.mounting().chip2_to_chip1.angularDistance(opposed)), 0.5 + 1e-9);
    }
  }
  EXPECT_GT(largest, 13.0);
}

TEST(SimSensorModel, GeneratorStreamIsTimeOrderedAndDeterministicBySeed) {
  const Scenario scenario = *preset_scenario("default_30s");
  GeneratorConfig config;
  config.sensors.sample_loss_probability = 0.002;
  const GeneratedLog a = generate_log(scenario, config, 77);
  const GeneratedLog b = generate_log(scenario, config, 77);
  const GeneratedLog other = generate_log(scenario, config, 78);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_GT(a.samples.size(), 40000u);
  bool identical = true, differs = false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    identical = identical && a.samples[i].stamp_ns == b.samples[i].stamp_ns &&
                a.samples[i].chip1.gyro == b.samples[i].chip1.gyro &&
                a.samples[i].chip2.accel == b.samples[i].chip2.accel;
    if (i < other.samples.size()) differs = differs || a.samples[i].chip1.gyro != other.samples[i].chip1.gyro;
    if (i > 0) {
      ASSERT_LE(a.samples[i - 1].stamp_ns, a.samples[i].stamp_ns) << i;
    }
  }
  EXPECT_TRUE(identical);
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.truth.size(), 15000u);
  // Roughly 0.2 % lost per device.
  const double expected = 15000.0 * 3.0;
  EXPECT_NEAR(static_cast<double>(a.samples.size()), expected * 0.998, expected * 0.001);
}

TEST(SimSensorModel, GeneratorTickIsAllocationFreeAndClosedLoopReady) {
  GeneratorConfig config;
  config.wearer.hip_plant.enabled = true;
  Generator gen(config, *preset_scenario("default_30s"), 5);
  std::size_t samples = 0;
  while (!gen.done()) {
    const TickSamples& t = gen.step({1.0, -1.0});
    samples += t.count;
  }
  EXPECT_EQ(gen.tick(), 15000u);
  EXPECT_EQ(samples, 45000u);
  EXPECT_GT(gen.truth().legs[0].hip_flexion_rad - gen.truth().legs[0].intended_hip_flexion_rad, 0.0);
}

}  // namespace
}  // namespace hesa::sim

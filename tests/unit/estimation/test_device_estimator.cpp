#include <gtest/gtest.h>

#include <limits>

#include "device_sample_helpers.hpp"
#include "estimation/device_estimator.hpp"

namespace hesa::estimation {
namespace {

constexpr std::int64_t kPeriodNs = 5'000'000;  // 200 Hz
const Vec3 kUp(0.0, 0.0, kStandardGravity_m_s2);

bool state_finite(const DeviceEstimatorState& s) {
  return s.sensor_to_world.coeffs().allFinite() && s.measurement.accel_m_s2.allFinite() &&
         s.measurement.gyro_rad_s.allFinite() && std::isfinite(s.accel_disagreement_m_s2) &&
         std::isfinite(s.gyro_disagreement_rad_s);
}

TEST(DeviceEstimator, StandingCalibrationRemovesBothChipsBiases) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(1);
  const Vec3 b1(0.02, -0.03, 0.01), b2(-0.015, 0.025, 0.02);
  std::int64_t t = 0;
  est.begin_calibration();
  for (int k = 0; k < 1000; ++k, t += kPeriodNs) {
    ASSERT_TRUE(
        est.update(testing::raw_dual_sample(t, kUp, Vec3::Zero(), b1, b2, rng), SampleUnits::kRaw));
    EXPECT_TRUE(est.state().flags.test(DeviceFlag::kNotCalibrated));
  }
  EXPECT_GT(est.calibration_duration_s(), 3.5);
  ASSERT_TRUE(est.finish_calibration());
  EXPECT_LT((est.calibration().bias[0].gyro_rad_s - b1).norm(), 5e-4);
  // chip 2's bias in its own axes
  EXPECT_LT((est.calibration().bias[1].gyro_rad_s - b2).norm(), 5e-4);
  EXPECT_NEAR(est.standing_gravity_in_sensor().norm(), kStandardGravity_m_s2, 0.01);
  // After calibration: fused rate ≈ 0 and no flag but resting.
  for (int k = 0; k < 400; ++k, t += kPeriodNs) {
    est.update(testing::raw_dual_sample(t, kUp, Vec3::Zero(), b1, b2, rng), SampleUnits::kRaw);
  }
  EXPECT_LT(est.state().measurement.gyro_rad_s.norm(), 2e-3);
  EXPECT_FALSE(est.state().flags.test(DeviceFlag::kNotCalibrated));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kResting));
  EXPECT_EQ(est.state().source, FusionSource::kBoth);
}

TEST(DeviceEstimator, CalibrationIsRefusedWhileMoving) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(2);
  est.begin_calibration();
  std::int64_t t = 0;
  for (int k = 0; k < 2000; ++k, t += kPeriodNs) {
    const double ph = 2.0 * kPi * k * 0.005;
    est.update(testing::raw_dual_sample(t, kUp, Vec3(0.0, 0.0, 1.5 * std::sin(ph)), Vec3::Zero(),
                                        Vec3::Zero(), rng),
               SampleUnits::kRaw);
  }
  EXPECT_FALSE(est.finish_calibration());
  EXPECT_FALSE(est.calibration().bias_valid);
}

TEST(DeviceEstimator, NanSampleIsRejectedWithFlagsAndNoNan) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(3);
  std::int64_t t = 0;
  for (int k = 0; k < 50; ++k, t += kPeriodNs) {
    est.update(testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng),
               SampleUnits::kRaw);
  }
  DeviceSample bad =
      testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
  bad.chip1.gyro[0] = std::numeric_limits<double>::quiet_NaN();
  bad.chip2.accel[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(est.update(bad, SampleUnits::kRaw));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kInvalidSample));
  EXPECT_TRUE(state_finite(est.state()));
  // One NaN chip: the other one carries the device.
  t += kPeriodNs;
  bad = testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
  bad.chip1.accel[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(est.update(bad, SampleUnits::kRaw));
  EXPECT_EQ(est.state().source, FusionSource::kChip2Only);
  EXPECT_TRUE(state_finite(est.state()));
}

TEST(DeviceEstimator, BackwardsAndRepeatedTimestampsAreRejected) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(4);
  const auto s = [&](std::int64_t t) {
    return testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
  };
  EXPECT_TRUE(est.update(s(1'000'000'000), SampleUnits::kRaw));
  EXPECT_FALSE(est.update(s(999'000'000), SampleUnits::kRaw));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kBadTimestamp));
  EXPECT_FALSE(est.update(s(1'000'000'000), SampleUnits::kRaw));
  EXPECT_EQ(est.state().rejected_samples, 2u);
  EXPECT_EQ(est.state().last_stamp_ns, 1'000'000'000);
  EXPECT_TRUE(est.update(s(1'005'000'000), SampleUnits::kRaw));
  EXPECT_FALSE(est.state().flags.test(DeviceFlag::kBadTimestamp));
  // A long gap is flagged and integrated as max_dt_s.
  EXPECT_TRUE(est.update(s(3'000'000'000), SampleUnits::kRaw));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kTimeGap));
  EXPECT_TRUE(state_finite(est.state()));
}

TEST(DeviceEstimator, SaturatedChannelIsFlagged) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(5);
  // 12 rad/s ≈ 690 °/s on x: beyond ±500 °/s.
  const auto s =
      testing::raw_dual_sample(0, kUp, Vec3(12.0, 0.0, 0.0), Vec3::Zero(), Vec3::Zero(), rng);
  EXPECT_EQ(s.chip1.gyro[0], 32767.0);
  EXPECT_TRUE(est.update(s, SampleUnits::kRaw));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kSaturated));
  EXPECT_EQ(est.state().chip1_saturated, 1u << 3);
  EXPECT_TRUE(state_finite(est.state()));
}

TEST(DeviceEstimator, DeadChipAllZerosOrConstantIsLeftOut) {
  DeviceEstimatorConfig cfg;
  cfg.dead_chip_samples = 20;
  DeviceEstimator est(cfg, DeviceCalibration{});
  std::mt19937 rng(6);
  std::int64_t t = 0;
  // Chip 2 all zeros: dead at once, chip 1 carries the device, disagreement not computed.
  for (int k = 0; k < 5; ++k, t += kPeriodNs) {
    DeviceSample s =
        testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
    s.chip2 = ChipReading{};
    EXPECT_TRUE(est.update(s, SampleUnits::kRaw));
    EXPECT_TRUE(est.state().flags.test(DeviceFlag::kChip2Dead));
    EXPECT_EQ(est.state().source, FusionSource::kChip1Only);
  }
  // Chip 1 frozen at a constant reading: dead after dead_chip_samples identical readings.
  const DeviceSample frozen =
      testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
  int dead_at = -1;
  for (int k = 0; k < 40; ++k, t += kPeriodNs) {
    DeviceSample s =
        testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng);
    s.chip1 = frozen.chip1;
    est.update(s, SampleUnits::kRaw);
    if (dead_at < 0 && est.state().flags.test(DeviceFlag::kChip1Dead)) dead_at = k;
  }
  EXPECT_EQ(dead_at, 19);
  EXPECT_EQ(est.state().source, FusionSource::kChip2Only);
  // Both chips dead: rejected, never NaN.
  DeviceSample both = frozen;
  both.stamp_ns = t;
  both.chip2 = ChipReading{};
  EXPECT_FALSE(est.update(both, SampleUnits::kRaw));
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kInvalidSample));
  EXPECT_TRUE(state_finite(est.state()));
}

TEST(DeviceEstimator, ChipDisagreementIsPublished) {
  DeviceEstimator est(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(7);
  // chip 2 reads 30 °/s more on its own z: disagreement ≈ 0.52 rad/s > 20 °/s warning.
  const auto s = testing::raw_dual_sample(0, kUp, Vec3::Zero(), Vec3::Zero(),
                                          Vec3(0.0, 0.0, deg_to_rad(30.0)), rng, 0.0);
  est.update(s, SampleUnits::kRaw);
  EXPECT_NEAR(est.state().gyro_disagreement_rad_s, deg_to_rad(30.0), 0.002);
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kDisagreement));
}

// S23 before the standing calibration: two chips whose zero-g offsets sit at opposite ends of
// the MPU-6050's factory tolerance (±50 mg x/y, ±80 mg z) differ by 0.21 g = 2.09 m/s², above
// the 2 m/s² threshold, without being faulty. Until the offsets are known the check allows for
// the tolerance; a chip reading half the gravity, or a jump after the calibration, still
// disagrees.
TEST(DeviceEstimator, S23_factory_offset_difference_is_no_disagreement_before_calibration) {
  DeviceEstimatorConfig cfg;
  DeviceEstimator est(cfg, DeviceCalibration{});
  EXPECT_TRUE(est.fusion().factory_tolerance());
  std::mt19937 rng(11);
  const double a_lsb_per_g = 32768.0 / 4.0;
  // chip 2 in its own axes (180° about x): +x, −y, −z of chip 1's offsets' opposites.
  const std::array<double, 3> offset1_g{0.05, 0.05, 0.08}, offset2_g{-0.05, 0.05, 0.08};
  const auto with_offsets = [&](DeviceSample s, double chip2_gain) {
    for (std::size_t i = 0; i < 3; ++i) {
      s.chip1.accel[i] += std::round(offset1_g[i] * a_lsb_per_g);
      s.chip2.accel[i] = std::round(s.chip2.accel[i] * chip2_gain + offset2_g[i] * a_lsb_per_g);
    }
    return s;
  };
  std::int64_t t = 0;
  double largest = 0.0;
  est.begin_calibration();
  for (int k = 0; k < 1000; ++k, t += kPeriodNs) {
    const DeviceSample s = with_offsets(
        testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng), 1.0);
    ASSERT_TRUE(est.update(s, SampleUnits::kRaw));
    largest = std::max(largest, est.state().accel_disagreement_m_s2);
    EXPECT_FALSE(est.state().flags.test(DeviceFlag::kDisagreement)) << "sample " << k;
  }
  EXPECT_LT(largest, 0.1);
  // A chip 2 reading half the gravity is no factory tolerance.
  {
    DeviceEstimator fresh(cfg, DeviceCalibration{});
    const DeviceSample s = with_offsets(
        testing::raw_dual_sample(0, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng), 0.5);
    fresh.update(s, SampleUnits::kRaw);
    EXPECT_GT(fresh.state().accel_disagreement_m_s2, 3.0);
    EXPECT_TRUE(fresh.state().flags.test(DeviceFlag::kDisagreement));
  }
  // After the calibration the offset difference is measured and the allowance ends.
  ASSERT_TRUE(est.finish_calibration());
  EXPECT_FALSE(est.fusion().factory_tolerance());
  for (int k = 0; k < 10; ++k, t += kPeriodNs) {
    const DeviceSample s = with_offsets(
        testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng), 1.0);
    est.update(s, SampleUnits::kRaw);
    EXPECT_LT(est.state().accel_disagreement_m_s2, 0.1);
  }
  DeviceSample shifted = with_offsets(
      testing::raw_dual_sample(t, kUp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rng), 1.0);
  shifted.chip2.accel[2] += std::round(0.25 * a_lsb_per_g);  // 2.45 m/s² along z
  est.update(shifted, SampleUnits::kRaw);
  EXPECT_TRUE(est.state().flags.test(DeviceFlag::kDisagreement));
}

TEST(DeviceEstimator, StateRoundTripGivesTheSameAnswer) {
  DeviceEstimator a(DeviceEstimatorConfig{}, DeviceCalibration{});
  std::mt19937 rng(8);
  std::vector<DeviceSample> log;
  for (int k = 0; k < 400; ++k) {
    log.push_back(testing::raw_dual_sample(k * kPeriodNs, kUp,
                                           Vec3(0.1, 0.2 * std::sin(k * 0.05), 0.0), Vec3::Zero(),
                                           Vec3::Zero(), rng));
  }
  for (int k = 0; k < 400; ++k) a.update(log[static_cast<std::size_t>(k)], SampleUnits::kRaw);
  DeviceEstimator b(DeviceEstimatorConfig{}, DeviceCalibration{});
  for (int k = 0; k < 200; ++k) b.update(log[static_cast<std::size_t>(k)], SampleUnits::kRaw);
  // The state carries everything but the filter internals; b continues from its own run.
  DeviceEstimator c = b;
  for (int k = 200; k < 400; ++k) c.update(log[static_cast<std::size_t>(k)], SampleUnits::kRaw);
  EXPECT_EQ(c.state().sensor_to_world.coeffs(), a.state().sensor_to_world.coeffs());
}

}  // namespace
}  // namespace hesa::estimation

namespace hesa::estimation {
namespace {

/// Static device, each chip with its own white noise and first-order Markov drifting bias
/// (thesis eq. 2.7–2.8, φ = 0.9995): the fused device's noise and its 1-s-average spread (bias
/// instability proxy) are lower than either chip's alone.
TEST(DeviceEstimator, FusedDeviceIsQuieterAndMoreStableThanEitherChip) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const double phi = 0.9995;
  const double sigma_w = 0.002 * std::sqrt(1.0 - phi * phi);  // stationary σ = 2 mrad/s
  Vec3 m1 = Vec3::Zero(), m2 = Vec3::Zero();
  DeviceEstimatorConfig cfg;
  cfg.filters.gyro_lowpass_enabled = false;  // compare raw noise levels
  DeviceEstimator fused(cfg, DeviceCalibration{});
  DeviceEstimator alone1(cfg, DeviceCalibration{});
  DeviceEstimator alone2(cfg, DeviceCalibration{});
  struct Acc {
    double s = 0, s2 = 0, bin = 0, b = 0, b2 = 0;
    int k = 0, nb = 0;
  };
  std::array<Acc, 3> acc{};
  const auto add = [](Acc& a, double v) {
    a.s += v;
    a.s2 += v * v;
    a.bin += v;
    if (++a.k % 200 == 0) {
      const double m = a.bin / 200.0;
      a.b += m;
      a.b2 += m * m;
      ++a.nb;
      a.bin = 0;
    }
  };
  for (int k = 0; k < 120000; ++k) {  // 10 min at 200 Hz
    for (int i = 0; i < 3; ++i) {
      m1[i] = phi * m1[i] + sigma_w * n(rng);
      m2[i] = phi * m2[i] + sigma_w * n(rng);
    }
    const DeviceSample s =
        testing::raw_dual_sample(k * kPeriodNs, kUp, Vec3::Zero(), m1, m2, rng, 3.0);
    DeviceSample s1 = s, s2 = s;
    s1.has_chip2 = false;
    s2.has_chip2 = false;
    s2.chip1 = s.chip2;  // chip 2 alone, in its own axes (z opposed: sign irrelevant for spread)
    fused.update(s, SampleUnits::kRaw);
    alone1.update(s1, SampleUnits::kRaw);
    alone2.update(s2, SampleUnits::kRaw);
    add(acc[0], fused.state().measurement.gyro_rad_s.z());
    add(acc[1], alone1.state().measurement.gyro_rad_s.z());
    add(acc[2], alone2.state().measurement.gyro_rad_s.z());
  }
  std::array<double, 3> noise{}, instability{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double mean = acc[i].s / acc[i].k;
    noise[i] = std::sqrt(acc[i].s2 / acc[i].k - mean * mean);
    const double bm = acc[i].b / acc[i].nb;
    instability[i] = std::sqrt(acc[i].b2 / acc[i].nb - bm * bm);
  }
  std::printf(
      "[ metric ] gyro z std (mrad/s): fused %.3f, chip1 %.3f, chip2 %.3f; 1-s mean std: "
      "fused %.3f, chip1 %.3f, chip2 %.3f\n",
      1e3 * noise[0], 1e3 * noise[1], 1e3 * noise[2], 1e3 * instability[0], 1e3 * instability[1],
      1e3 * instability[2]);
  for (std::size_t c = 1; c < 3; ++c) {
    EXPECT_LT(noise[0], 0.8 * noise[c]);
    EXPECT_GT(noise[0], 0.6 * noise[c]);  // ≈ 1/√2: two-sided
    EXPECT_LT(instability[0], 0.85 * instability[c]);
  }
}

}  // namespace
}  // namespace hesa::estimation

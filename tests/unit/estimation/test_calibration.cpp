#include <gtest/gtest.h>

#include <random>

#include "common/units.hpp"
#include "estimation/rest_detector.hpp"
#include "estimation/static_bias_calibrator.hpp"
#include "synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

ImuSi still_sample(const Vec3& up_in_sensor, const Vec3& accel_bias, const Vec3& gyro_bias,
                   std::mt19937& rng, double noise = 0.02) {
  std::normal_distribution<double> n(0.0, noise);
  ImuSi x;
  x.accel_m_s2 = kStandardGravity_m_s2 * up_in_sensor.normalized() + accel_bias +
                 Vec3(n(rng), n(rng), n(rng));
  x.gyro_rad_s = gyro_bias + 0.1 * Vec3(n(rng), n(rng), n(rng));
  return x;
}

TEST(RestDetector, StillAfterTheWindowAndNotWhileMoving) {
  RestDetector r{RestDetectorConfig{}};
  std::mt19937 rng(1);
  const double dt = 0.005;
  for (int k = 0; k < 150; ++k) r.update(still_sample(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), rng), dt);
  EXPECT_FALSE(r.state().resting);  // 0.75 s < 1 s window
  for (int k = 0; k < 100; ++k) r.update(still_sample(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), rng), dt);
  EXPECT_TRUE(r.state().resting);
  // A single rotating sample restarts the window.
  ImuSi moving = still_sample(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), rng);
  moving.gyro_rad_s = Vec3(0.0, 0.3, 0.0);
  r.update(moving, dt);
  EXPECT_FALSE(r.state().resting);
  EXPECT_EQ(r.state().still_time_s, 0.0);
  // Walking-like specific force swings are motion even with a small gyro.
  for (int k = 0; k < 400; ++k) {
    ImuSi x = still_sample(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), rng);
    x.accel_m_s2.z() += 2.0 * std::sin(2.0 * kPi * 2.0 * k * dt);
    r.update(x, dt);
    EXPECT_FALSE(r.state().resting) << k;
  }
  // A NaN sample is motion.
  ImuSi bad;
  bad.gyro_rad_s.x() = std::nan("");
  r.update(bad, dt);
  EXPECT_FALSE(r.state().resting);
}

TEST(StaticBias, OnePoseGyroMeanAndAccelAlongGravity) {
  StaticBiasCalibrator cal{StaticBiasConfig{}};
  std::mt19937 rng(2);
  const Vec3 up = Vec3(0.1, 0.2, 1.0).normalized();
  const Vec3 ab(0.05, -0.08, 0.12);
  const Vec3 gb(0.01, -0.02, 0.015);
  for (int k = 0; k < 2000; ++k) cal.add(still_sample(up, ab, gb, rng), 0.005);
  EXPECT_TRUE(cal.finish_pose());
  const auto r = cal.solve();
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.accel_method, AccelBiasMethod::kAlongGravity);
  EXPECT_LT((r.bias.gyro_rad_s - gb).norm(), 1e-3);
  // Only the component along gravity is observable: it must match, the rest is not claimed.
  const Vec3 g = (kStandardGravity_m_s2 * up + ab).normalized();
  EXPECT_NEAR(r.bias.accel_m_s2.dot(g), ab.dot(up), 2e-3);
  EXPECT_LT((r.bias.accel_m_s2 - r.bias.accel_m_s2.dot(g) * g).norm(), 1e-4);
  EXPECT_LT((r.gravity_direction_in_sensor - g).norm(), 1e-3);
}

TEST(StaticBias, SixPosesGiveTheFullAccelBias) {
  StaticBiasCalibrator cal{StaticBiasConfig{}};
  std::mt19937 rng(3);
  const Vec3 ab(0.15, -0.08, 0.22);
  for (const Vec3& up : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
                         Vec3(0, 0.3, 1), Vec3(0.2, 0, -1)}) {
    for (int k = 0; k < 1000; ++k) cal.add(still_sample(up, ab, Vec3::Zero(), rng), 0.005);
    ASSERT_TRUE(cal.finish_pose());
  }
  const auto r = cal.solve();
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.accel_method, AccelBiasMethod::kSphereFit);
  EXPECT_LT((r.bias.accel_m_s2 - ab).norm(), 3e-3);
  EXPECT_LT(r.accel_residual_m_s2, 3e-3);
}

TEST(StaticBias, ShortPoseIsRefusedAndNanIgnored) {
  StaticBiasCalibrator cal{StaticBiasConfig{}};
  std::mt19937 rng(4);
  for (int k = 0; k < 100; ++k) cal.add(still_sample(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), rng), 0.005);
  ImuSi bad;
  bad.accel_m_s2.x() = std::nan("");
  cal.add(bad, 0.005);
  EXPECT_NEAR(cal.current_duration_s(), 0.5, 1e-12);
  EXPECT_FALSE(cal.finish_pose());  // 0.5 s < 2 s
  EXPECT_FALSE(cal.solve().valid);
}

}  // namespace
}  // namespace hesa::estimation

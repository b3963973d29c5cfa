// The fast OrientationFilter against the plain reference (orientation_filter_reference.hpp): the
// same quaternions to 1e-12 on generated walking (all three devices, mounting errors, gyro bias,
// noise, a stop) and on the unusual paths (first sample, bad samples, upside down, saturation).
// The ten BROAD trials are compared in tests/integration/broad/test_broad_reference.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "estimation/orientation_filter.hpp"
#include "estimation/orientation_filter_reference.hpp"
#include "tests/unit/estimation/synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

constexpr double kTolerance = 1e-12;

struct Pair {
  OrientationFilter fast;
  OrientationFilterReference reference;
  double max_q_difference = 0.0;
  double max_bias_difference = 0.0;
  explicit Pair(const OrientationFilterConfig& c) : fast(c), reference(c) {}
  void update(const Vec3& gyro, const Vec3& accel, double dt) {
    fast.update(gyro, accel, dt);
    reference.update(gyro, accel, dt);
    const auto& f = fast.state();
    const auto& r = reference.state();
    max_q_difference = std::max(max_q_difference,
                                (f.sensor_to_world.coeffs() - r.sensor_to_world.coeffs()).norm());
    max_bias_difference =
        std::max(max_bias_difference, (f.gyro_bias_rad_s - r.gyro_bias_rad_s).norm());
    ASSERT_EQ(f.flags, r.flags);
    ASSERT_EQ(f.at_rest, r.at_rest);
    ASSERT_EQ(f.accepted_samples, r.accepted_samples);
  }
};

TEST(OrientationFilterReference, SameQuaternionsOnGeneratedWalking) {
  testing::WalkScenario scenario;
  scenario.stop_at_s = 30.0;
  const testing::WalkRun run = testing::SyntheticWalk(scenario).run();
  const double dt = 1.0 / scenario.rate_hz;
  OrientationFilterConfig c;
  c.nominal_time_step_s = dt;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    Pair p(c);
    std::size_t n = 0;
    for (const DeviceSample& s : run.samples) {
      if (index(s.device) != d) continue;
      p.update(Vec3(s.chip1.gyro[0], s.chip1.gyro[1], s.chip1.gyro[2]),
               Vec3(s.chip1.accel[0], s.chip1.accel[1], s.chip1.accel[2]), dt);
      ++n;
    }
    std::printf("device %zu: %zu samples, max |q_fast - q_reference| %.2e, bias %.2e\n", d, n,
                p.max_q_difference, p.max_bias_difference);
    EXPECT_GT(n, 10000u);
    EXPECT_LT(p.max_q_difference, kTolerance) << d;
    EXPECT_LT(p.max_bias_difference, kTolerance) << d;
    // The motion bias moved (the walk's gyro bias is 0.02 rad/s per axis, partly unobserved by
    // the standing rest): the equivalence covers that path too.
    EXPECT_GT((p.fast.state().gyro_bias_rad_s - p.fast.state().rest_gyro_bias_rad_s).norm(), 0.0);
  }
}

TEST(OrientationFilterReference, SameOnTheRarePaths) {
  OrientationFilterConfig c;
  c.gyro_saturation_rad_s = 30.0;
  c.accel_saturation_m_s2 = 150.0;
  c.init_time_s = 0.2;
  Pair p(c);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 g(0.0, 0.0, kStandardGravity_m_s2);
  p.update(Vec3(0.1, 0, 0), g, 0.0);  // first sample, invalid dt: the nominal one
  for (int i = 0; i < 500; ++i) p.update(Vec3(0.01, -0.02, 0.005), g, 0.004);
  p.update(Vec3(nan, 0, 0), g, 0.004);                   // ignored
  p.update(Vec3::Zero(), g, -1.0);                       // ignored
  p.update(Vec3(31.0, 0, 0), Vec3(0, 0, 200.0), 0.004);  // saturated
  for (int i = 0; i < 2000; ++i) {                       // a turn onto the head, jittered dt
    const double dt = 0.004 + 0.0005 * ((i % 7) - 3) / 3.0;
    p.update(Vec3(1.5, 0.2, -0.1), Vec3(0.0, 9.0 * std::sin(i * 0.006), -9.0 * std::cos(i * 0.006)),
             dt);
  }
  for (int i = 0; i < 1000; ++i) p.update(Vec3::Zero(), -g, 0.004);  // upside down at rest
  EXPECT_LT(p.max_q_difference, kTolerance);
  EXPECT_LT(p.max_bias_difference, kTolerance);
  EXPECT_EQ(p.fast.state().ignored_samples, 2u);
}

TEST(OrientationFilterReference, SetGyroBiasStartsFromIt) {
  OrientationFilterConfig c;
  Pair p(c);
  const Vec3 bias(0.2, -0.3, 0.1);  // an uncalibrated MPU6050: ±20 °/s per axis
  p.fast.set_gyro_bias(bias);
  p.reference.set_gyro_bias(bias);
  for (int i = 0; i < 3000; ++i) p.update(bias, Vec3(0, 0, kStandardGravity_m_s2), 0.005);
  EXPECT_LT(p.max_q_difference, kTolerance);
  // No heading drift from the 0.1 rad/s vertical-axis bias: it was given.
  EXPECT_LT(p.fast.state().sensor_to_world.vec().norm(), 1e-9);
}

}  // namespace
}  // namespace hesa::estimation

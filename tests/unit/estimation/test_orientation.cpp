#include <gtest/gtest.h>

#include "common/units.hpp"
#include "estimation/interim_orientation_filter.hpp"
#include "synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

double tilt_error_deg(const Quat& q, const Mat3& truth_sensor_to_world) {
  const Vec3 up_est = q.conjugate() * Vec3::UnitZ();
  const Vec3 up_true = truth_sensor_to_world.transpose() * Vec3::UnitZ();
  return rad_to_deg(std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)));
}

TEST(InterimOrientationFilter, InitialisesFromPureTilt) {
  InterimOrientationFilter f{InterimOrientationFilterConfig{}};
  const Mat3 r = testing::rot(Vec3(1, 2, 0), deg_to_rad(30.0));  // sensor → world
  const Vec3 accel = r.transpose() * Vec3(0, 0, kStandardGravity_m_s2);
  f.update(Vec3::Zero(), accel, 0.005);
  ASSERT_TRUE(f.state().initialised);
  EXPECT_LT(tilt_error_deg(f.state().sensor_to_world, r), 1e-6);
}

TEST(InterimOrientationFilter, IntegratesAKnownRotationAndCorrectsTilt) {
  InterimOrientationFilter f{InterimOrientationFilterConfig{}};
  const double dt = 0.005;
  f.update(Vec3::Zero(), Vec3(0, 0, kStandardGravity_m_s2), dt);
  // 90° about z in 1 s: heading changes, no tilt.
  for (int k = 0; k < 200; ++k) f.update(Vec3(0, 0, kPi / 2.0), Vec3(0, 0, kStandardGravity_m_s2), dt);
  const Quat want(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  EXPECT_LT(f.state().sensor_to_world.angularDistance(want), 1e-9);
  // Start 20° wrong in tilt; gravity pulls it back within a few time constants.
  f.set_state({Quat(Eigen::AngleAxisd(deg_to_rad(20.0), Vec3::UnitX())), true});
  for (int k = 0; k < 2000; ++k) f.update(Vec3::Zero(), Vec3(0, 0, kStandardGravity_m_s2), dt);
  EXPECT_LT(tilt_error_deg(f.state().sensor_to_world, Mat3::Identity()), 0.01);
}

TEST(InterimOrientationFilter, IgnoresNonFiniteInput) {
  InterimOrientationFilter f{InterimOrientationFilterConfig{}};
  f.update(Vec3::Zero(), Vec3(0, 0, 9.8), 0.005);
  const Quat before = f.state().sensor_to_world;
  f.update(Vec3(std::nan(""), 0, 0), Vec3(0, 0, 9.8), 0.005);
  f.update(Vec3::Zero(), Vec3(0, 0, 9.8), -0.005);
  EXPECT_EQ(f.state().sensor_to_world.coeffs(), before.coeffs());
}

}  // namespace
}  // namespace hesa::estimation

#include <gtest/gtest.h>

#include <random>

#include "common/units.hpp"
#include "estimation/hip_kinematics.hpp"
#include "synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

using testing::rot;

TEST(HipAngles, ZxyDecompositionOfConstructedRotationsBothSides) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double f = deg_to_rad(60.0) * u(rng) + deg_to_rad(20.0);
    const double a = deg_to_rad(40.0) * u(rng);
    const double r = deg_to_rad(45.0) * u(rng);
    // Right hip: Rz(flex)·Rx(add)·Ry(rot), built from AngleAxis products (independent of compose).
    const Mat3 right = rot(Vec3::UnitZ(), f) * rot(Vec3::UnitX(), a) * rot(Vec3::UnitY(), r);
    const HipAngles hr = hip_angles_from_relative(right, Side::kRight);
    EXPECT_NEAR(hr.flexion_rad, f, 1e-12);
    EXPECT_NEAR(hr.adduction_rad, a, 1e-12);
    EXPECT_NEAR(hr.internal_rotation_rad, r, 1e-12);
    // Left hip: mirrored, Rz(flex)·Rx(−add)·Ry(−rot).
    const Mat3 left = rot(Vec3::UnitZ(), f) * rot(Vec3::UnitX(), -a) * rot(Vec3::UnitY(), -r);
    const HipAngles hl = hip_angles_from_relative(left, Side::kLeft);
    EXPECT_NEAR(hl.flexion_rad, f, 1e-12);
    EXPECT_NEAR(hl.adduction_rad, a, 1e-12);
    EXPECT_NEAR(hl.internal_rotation_rad, r, 1e-12);
    EXPECT_LT((relative_from_hip_angles(hl, Side::kLeft) - left).norm(), 1e-12);
  }
}

TEST(HipAngles, PositiveFlexionMovesTheThighForward) {
  // REFERENCE §1: +z (right) rotation turns +y toward −x: the knee (−y end) goes anterior (+x).
  const Mat3 rel = rot(Vec3::UnitZ(), deg_to_rad(30.0));
  const Vec3 knee = rel * Vec3(0, -1, 0);
  EXPECT_GT(knee.x(), 0.4);
  EXPECT_GT(hip_angles_from_relative(rel, Side::kLeft).flexion_rad, 0.0);
  // Adduction on the right hip moves the knee toward the midline (−z, left).
  const Vec3 knee_r = rot(Vec3::UnitX(), deg_to_rad(10.0)) * Vec3(0, -1, 0);
  EXPECT_LT(knee_r.z(), 0.0);
}

TEST(HipKinematics, FlexionVelocityFromGyrosMatchesFiniteDifferences) {
  testing::WalkScenario sc;
  const testing::SyntheticWalk walk(sc);
  for (Side side : {Side::kLeft, Side::kRight}) {
    HipKinematicsConfig cfg;
    cfg.constraint_enabled = false;
    HipKinematics hk(cfg, side);
    const DeviceId d = thigh_of(side);
    for (double t = 7.0; t < 12.0; t += 0.173) {
      hk.update(Quat(walk.torso_to_world(t)), walk.world_rate(DeviceId::kTorso, t),
                Quat(walk.segment_to_world(d, t)), walk.world_rate(d, t), 0.0);
      ASSERT_TRUE(hk.state().valid);
      double f, a, r, f1, f2;
      walk.hip(t, side, f, a, r);
      walk.hip(t - 1e-5, side, f1, a, r);
      walk.hip(t + 1e-5, side, f2, a, r);
      EXPECT_NEAR(hk.state().angles.flexion_rad, f, 1e-9);
      EXPECT_NEAR(hk.state().flexion_velocity_rad_s, (f2 - f1) / 2e-5, 1e-5) << t;
    }
  }
}

TEST(HipKinematics, HeadingResetZeroesRotationAndConstraintBoundsDrift) {
  HipKinematicsConfig cfg;
  HipKinematics hk(cfg, Side::kRight);
  const Mat3 c = testing::standing_segment_to_world();
  const Quat torso(rot(Vec3::UnitZ(), 0.4) * c);
  Quat thigh(rot(Vec3::UnitZ(), -1.1) * c);  // other device, other arbitrary heading
  hk.reset_heading(torso, thigh);
  hk.update(torso, Vec3::Zero(), thigh, Vec3::Zero(), 0.0);
  EXPECT_NEAR(hk.state().angles.internal_rotation_rad, 0.0, 1e-12);
  EXPECT_NEAR(hk.state().angles.flexion_rad, 0.0, 1e-12);
  // The thigh's heading drifts 0.1 °/s for 200 s: the rotation stays bounded near r·τ = 1°.
  const double drift = deg_to_rad(0.1);
  const double dt = 0.01;
  double max_rot = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    thigh = Quat(rot(Vec3::UnitZ(), -1.1 + drift * k * dt) * c);
    hk.update(torso, Vec3::Zero(), thigh, Vec3(0, 0, drift), dt);
    max_rot = std::max(max_rot, std::abs(hk.state().angles.internal_rotation_rad));
  }
  EXPECT_NEAR(rad_to_deg(hk.state().angles.internal_rotation_rad), 1.0, 0.05);
  EXPECT_LT(rad_to_deg(max_rot), 1.05);
  // Without the constraint the error would be 20°.
  // A jump beyond the hard limit is bounded at once.
  thigh = Quat(rot(Vec3::UnitZ(), 1.0) * thigh.toRotationMatrix());
  hk.update(torso, Vec3::Zero(), thigh, Vec3::Zero(), dt);
  EXPECT_LE(std::abs(rad_to_deg(hk.state().angles.internal_rotation_rad)), 30.0 + 1e-9);
}

TEST(HipKinematics, NonFiniteInputKeepsLastValuesAndFlagsInvalid) {
  HipKinematics hk(HipKinematicsConfig{}, Side::kLeft);
  const Quat q(testing::standing_segment_to_world());
  hk.update(q, Vec3::Zero(), q, Vec3::Zero(), 0.01);
  ASSERT_TRUE(hk.state().valid);
  hk.update(q, Vec3(std::nan(""), 0, 0), q, Vec3::Zero(), 0.01);
  EXPECT_FALSE(hk.state().valid);
  EXPECT_TRUE(std::isfinite(hk.state().angles.flexion_rad));
  EXPECT_TRUE(std::isfinite(hk.state().flexion_velocity_rad_s));
}

}  // namespace
}  // namespace hesa::estimation

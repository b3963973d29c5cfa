// OrientationFilter: bad inputs (S19, S22, S24), the accelerometer trust, a restored state's
// norm, and the configuration's keys and ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/schema.hpp"
#include "common/units.hpp"
#include "estimation/inclination_error.hpp"
#include "estimation/orientation_filter.hpp"

namespace hesa::estimation {
namespace {

constexpr double kG = kStandardGravity_m_s2;
const Vec3 kUp = Vec3::UnitZ();

/// Rotation angle of q (rad, in [0, π]).
double angle_rad(const Quat& q) { return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())); }

bool has(const OrientationFilter& f, OrientationFlag flag) {
  return has_flag(f.state().flags, flag);
}

TEST(OrientationFilter, S24_NonFiniteInputIsIgnoredAndFlaggedNeverNaNOut) {
  OrientationFilter f{OrientationFilterConfig{}};
  for (int i = 0; i < 100; ++i) f.update(Vec3(0.1, 0, 0), Vec3(0, 1, kG), 0.01);
  const OrientationFilterState before = f.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3 bad_inputs[] = {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(0, 0, -inf)};
  for (const Vec3& bad : bad_inputs) {
    f.update(bad, Vec3(0, 0, kG), 0.01);
    EXPECT_TRUE(has(f, OrientationFlag::kInputNonFinite));
    f.update(Vec3::Zero(), bad, 0.01);
    EXPECT_TRUE(has(f, OrientationFlag::kInputNonFinite));
    EXPECT_EQ(f.state().sensor_to_world.coeffs(), before.sensor_to_world.coeffs());
  }
  EXPECT_EQ(f.state().ignored_samples, before.ignored_samples + 6);
  f.update(Vec3(0.1, 0, 0), Vec3(0, 1, kG), 0.01);  // the next good sample is used again
  EXPECT_EQ(f.state().flags & ~static_cast<std::uint32_t>(OrientationFlag::kInitialising), 0u);
  EXPECT_EQ(f.state().accepted_samples, before.accepted_samples + 1);
}

TEST(OrientationFilter, S24_NaNBeforeTheFirstGoodSampleKeepsItUninitialised) {
  OrientationFilter f{OrientationFilterConfig{}};
  f.update(Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), Vec3(0, 0, kG), 0.01);
  EXPECT_TRUE(has(f, OrientationFlag::kInputNonFinite));
  EXPECT_TRUE(has(f, OrientationFlag::kNotInitialised));
  EXPECT_TRUE(f.state().sensor_to_world.coeffs().allFinite());
}

TEST(OrientationFilter, S19_BadTimeStepsAreIgnoredAndFlagged) {
  OrientationFilter f{OrientationFilterConfig{}};
  f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  const Quat q = f.state().sensor_to_world;
  for (double dt : {0.0, -0.01, 5.0, std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::infinity()}) {
    f.update(Vec3(1, 0, 0), Vec3(0, 0, kG), dt);
    EXPECT_TRUE(has(f, OrientationFlag::kBadTimeStep)) << dt;
    EXPECT_EQ(f.state().sensor_to_world.coeffs(), q.coeffs()) << dt;
  }
}

TEST(OrientationFilter, S24_GarbageInputNeverProducesNaN) {
  OrientationFilter f{OrientationFilterConfig{}};
  f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  const Vec3 garbage[] = {Vec3::Constant(1e300), Vec3::Constant(-1e300), Vec3(1e-300, 0, 0),
                          Vec3::Zero(), Vec3::Constant(std::numeric_limits<double>::max())};
  for (const Vec3& g : garbage) {
    for (const Vec3& a : garbage) {
      f.update(g, a, 0.01);
      ASSERT_TRUE(f.state().sensor_to_world.coeffs().allFinite());
      ASSERT_NEAR(f.state().sensor_to_world.norm(), 1.0, 1e-12);
      ASSERT_TRUE(f.state().up_in_sensor().allFinite());
      ASSERT_TRUE(f.state().gyro_bias_rad_s.allFinite());
    }
  }
  f.update(Vec3::Constant(1e300), Vec3(0, 0, kG), 0.01);  // ω·dt overflows the integration
  EXPECT_TRUE(has(f, OrientationFlag::kStateNonFinite));
  // Zero specific force for a long time (free fall, a dead accelerometer): gravity implausible.
  for (int i = 0; i < 2000; ++i) f.update(Vec3::Zero(), Vec3::Zero(), 0.01);
  EXPECT_TRUE(has(f, OrientationFlag::kGravityImplausible));
  EXPECT_NE(f.state().flags & kOrientationInvalidFlags, 0u);
  EXPECT_TRUE(f.state().sensor_to_world.coeffs().allFinite());
}

TEST(OrientationFilter, S22_SaturatedChannelsAreFlaggedAndSaturatedAccelIsNotUsed) {
  OrientationFilterConfig c;
  c.gyro_saturation_rad_s = deg_to_rad(500.0);
  c.accel_saturation_m_s2 = 4.0 * kG;
  OrientationFilter f{c};
  for (int i = 0; i < 300; ++i) f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  f.update(Vec3(deg_to_rad(500.0), 0, 0), Vec3(0, 0, kG), 1e-4);
  EXPECT_TRUE(has(f, OrientationFlag::kGyroSaturated));
  const Quat q = f.state().sensor_to_world;
  for (int i = 0; i < 300; ++i) f.update(Vec3::Zero(), Vec3(4.0 * kG, 0, 0), 0.01);
  EXPECT_TRUE(has(f, OrientationFlag::kAccelSaturated));
  EXPECT_EQ(f.state().accel_weight, 0.0);
  EXPECT_LT(angle_rad(q.conjugate() * f.state().sensor_to_world), 1e-12);  // tilt unchanged
}

// Reduced trust far from 1 g, when configured: a resting sensor pushed sideways at 5 g for 1.5 s
// (a crash, a sustained impact): with trust 15/40 m/s² the tilt barely moves; with the default
// (no distrust below 50 m/s² of deviation: the inertial-frame low-pass already averages out
// bounded-velocity accelerations, and distrust costs accuracy on fast translation) it is pulled
// towards the false vertical.
TEST(OrientationFilter, SustainedSpecificForceFarFromOneGHasReducedTrustWhenConfigured) {
  auto run = [](const OrientationFilterConfig& c, bool* distrusted) {
    OrientationFilter f{c};
    for (int i = 0; i < 3000; ++i) f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.001);
    for (int i = 0; i < 1500; ++i) {
      f.update(Vec3::Zero(), Vec3(5.0 * kG, 0, kG), 0.001);
      if (has(f, OrientationFlag::kAccelDistrusted)) *distrusted = true;
    }
    return rad_to_deg(inclination_error_rad(f.state().sensor_to_world, Quat::Identity()));
  };
  OrientationFilterConfig distrusting;
  distrusting.accel_trust_full_m_s2 = 15.0;
  distrusting.accel_trust_zero_m_s2 = 40.0;
  bool distrusted = false;
  const double with_trust_deg = run(distrusting, &distrusted);
  EXPECT_TRUE(distrusted);
  bool unused = false;
  const double full_trust_deg = run(OrientationFilterConfig{}, &unused);
  EXPECT_FALSE(unused);
  std::printf("tilt after 1.5 s at 5 g sideways: %.2f deg (default, full trust: %.2f deg)\n",
              with_trust_deg, full_trust_deg);
  EXPECT_LT(with_trust_deg, 0.5 * full_trust_deg);
  EXPECT_GT(full_trust_deg, 10.0);
}

TEST(OrientationFilter, S24_NormErrorOfARestoredStateIsFlaggedAndRenormalised) {
  OrientationFilter f{OrientationFilterConfig{}};
  f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  OrientationFilterState s = f.state();
  s.sensor_to_inertial.coeffs() *= 1.1;
  f.set_state(s);
  f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  EXPECT_TRUE(has(f, OrientationFlag::kNormError));
  EXPECT_NEAR(f.state().norm_error, 0.1, 1e-9);
  EXPECT_NEAR(f.state().sensor_to_world.norm(), 1.0, 1e-12);
  f.update(Vec3::Zero(), Vec3(0, 0, kG), 0.01);
  EXPECT_FALSE(has(f, OrientationFlag::kNormError));
}

TEST(OrientationFilterConfig, DescribeListsEveryKeyWithTheStructDefaults) {
  OrientationFilterConfig c;
  c.accel_time_constant_s = 99.0;  // describe() fills defaults into the target
  schema::Section s("orientation", "orientation filter");
  describe(s, c);
  EXPECT_EQ(s.fields().size(), 20u);
  const OrientationFilterConfig defaults{};
  EXPECT_EQ(c.accel_time_constant_s, defaults.accel_time_constant_s);
  for (const auto& field : s.fields()) {
    EXPECT_FALSE(field.required) << field.key;
    ASSERT_TRUE(field.default_number.has_value()) << field.key;
    EXPECT_GE(*field.default_number, field.min) << field.key;
    EXPECT_LE(*field.default_number, field.max) << field.key;
  }
  ASSERT_NE(s.find_field("rest_gyro_threshold_rad_s"), nullptr);
  EXPECT_EQ(s.orderings().size(), 1u);
}

TEST(OrientationFilterConfig, InvalidValuesAreRefusedNamingTheKey) {
  OrientationFilterConfig c;
  c.accel_time_constant_s = -1.0;
  try {
    OrientationFilter f{c};
    FAIL() << "accepted a negative time constant";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("orientation.accel_time_constant_s"), std::string::npos);
  }
  OrientationFilterConfig order;
  order.accel_trust_full_m_s2 = 20.0;
  order.accel_trust_zero_m_s2 = 10.0;
  EXPECT_THROW(OrientationFilter{order}, std::invalid_argument);
  OrientationFilterConfig nan;
  nan.rest_min_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OrientationFilter{nan}, std::invalid_argument);
}

}  // namespace
}  // namespace hesa::estimation

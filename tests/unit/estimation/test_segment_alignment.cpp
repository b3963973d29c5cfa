#include <gtest/gtest.h>

#include <random>

#include "common/units.hpp"
#include "estimation/segment_alignment.hpp"
#include "synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

double axis_error_deg(const Vec3& a, const Vec3& b) {
  return rad_to_deg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

/// Random mounting errors up to 15°: standing gives the vertical, the first strides the flexion
/// axis; the learnt segment → sensor rotation must match the true mounting.
TEST(SegmentAlignment, AbsorbsRandom15DegreeMountingErrors) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    testing::WalkScenario sc;
    sc.seed = seed;
    sc.walking_s = 20.0;
    sc.turn_rate_rad_s = 0.0;
    const testing::SyntheticWalk walk(sc);
    std::mt19937 rng(seed * 17);
    for (DeviceId d : {DeviceId::kThighLeft, DeviceId::kThighRight}) {
      const Mat3 mount = testing::random_rotation(rng, deg_to_rad(15.0));  // segment → sensor
      SegmentAlignment al{SegmentAlignmentConfig{}};
      // Standing: gravity in the sensor.
      const Mat3 sensor0 = walk.segment_to_world(d, 1.0) * mount.transpose();
      al.set_vertical(sensor0.transpose() * Vec3::UnitZ() * kStandardGravity_m_s2);
      al.begin_learning();
      bool done = false;
      for (double t = sc.standing_s; t < sc.standing_s + sc.walking_s && !done; t += 0.005) {
        const Mat3 sensor = walk.segment_to_world(d, t) * mount.transpose();
        const Vec3 w = sensor.transpose() * walk.world_rate(d, t);
        done = al.update_walking(w, sensor.transpose() * Vec3::UnitZ(), 0.005, false);
      }
      ASSERT_TRUE(done) << seed;
      const Mat3 got = al.segment_to_sensor().toRotationMatrix();
      EXPECT_LT(axis_error_deg(got.col(1), mount.col(1)), 1e-6) << seed;
      // Flexion axis: the thigh also rotates in adduction/rotation; the principal axis stays
      // within a few degrees of the true z.
      EXPECT_LT(axis_error_deg(got.col(2), mount.col(2)), 4.0) << "seed " << seed;
      EXPECT_LT(axis_error_deg(got.col(0), mount.col(0)), 4.0) << "seed " << seed;
    }
  }
}

TEST(SegmentAlignment, TorsoHeadingFromNominalAndFallbackWhenNominalIsVertical) {
  SegmentAlignmentConfig cfg;
  cfg.learn_flexion_axis = false;
  SegmentAlignment al(cfg);
  al.set_vertical(Vec3(0.0, 9.0, 1.0));
  EXPECT_TRUE(al.learning_complete());
  const Mat3 a = al.segment_to_sensor().toRotationMatrix();
  EXPECT_NEAR(a.col(1).dot(Vec3(0.0, 9.0, 1.0).normalized()), 1.0, 1e-12);
  EXPECT_GT(a.col(0).x(), 0.99);  // nominal anterior kept
  // A sensor mounted with its x axis up: the anterior axis is taken from another sensor axis.
  SegmentAlignment b(cfg);
  b.set_vertical(Vec3(9.8, 0.0, 0.3));
  const Mat3 bm = b.segment_to_sensor().toRotationMatrix();
  EXPECT_NEAR(bm.col(0).dot(bm.col(1)), 0.0, 1e-12);
  EXPECT_NEAR(bm.determinant(), 1.0, 1e-12);
}

TEST(SegmentAlignment, NoDominantAxisIsNotAccepted) {
  SegmentAlignment al{SegmentAlignmentConfig{}};
  al.set_vertical(Vec3::UnitY());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  bool done = false;
  for (int k = 0; k < 10000; ++k) {
    done = done || al.update_walking(Vec3(n(rng), 0.0, n(rng)), Vec3::UnitY(), 0.005, false);
  }
  EXPECT_FALSE(done);  // isotropic rotation in the horizontal plane: no flexion axis
  EXPECT_FALSE(al.learning_complete());
}

}  // namespace
}  // namespace hesa::estimation

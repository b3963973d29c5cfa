#include <gtest/gtest.h>

#include "estimation/dual_chip_fusion.hpp"
#include "synthetic_walk.hpp"

namespace hesa::estimation {
namespace {

TEST(DualChipFusion, DefaultMountingIs180AboutX) {
  const DualChipFusion f{DualChipFusionConfig{}};
  Mat3 want;
  want << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  EXPECT_EQ(f.chip2_to_chip1(), want);
}

TEST(DualChipFusion, CommonModeErrorInEachChipsOwnAxesCancelsOnOpposedAxes) {
  const DualChipFusion f{DualChipFusionConfig{}};
  const Vec3 true_gyro(0.3, -0.7, 1.1);
  const Vec3 true_accel(1.0, 2.0, 9.0);
  const Mat3 m = f.chip2_to_chip1();
  // Each chip adds the SAME drift along its own axes (e.g. temperature, same sign per chip).
  const Vec3 drift_gyro(0.02, 0.05, -0.04);
  const Vec3 drift_accel(0.1, 0.3, -0.2);
  ImuSi c1, c2;
  c1.gyro_rad_s = true_gyro + drift_gyro;
  c1.accel_m_s2 = true_accel + drift_accel;
  c2.gyro_rad_s = m.transpose() * true_gyro + drift_gyro;  // chip 2 reports in its own axes
  c2.accel_m_s2 = m.transpose() * true_accel + drift_accel;
  const auto out = f.fuse(c1, true, &c2, true);
  EXPECT_EQ(out.source, FusionSource::kBoth);
  // y and z oppose: the drift cancels exactly; x is shared: it stays.
  EXPECT_NEAR(out.fused.gyro_rad_s.y(), true_gyro.y(), 1e-15);
  EXPECT_NEAR(out.fused.gyro_rad_s.z(), true_gyro.z(), 1e-15);
  EXPECT_NEAR(out.fused.accel_m_s2.y(), true_accel.y(), 1e-15);
  EXPECT_NEAR(out.fused.accel_m_s2.z(), true_accel.z(), 1e-15);
  EXPECT_NEAR(out.fused.gyro_rad_s.x(), true_gyro.x() + drift_gyro.x(), 1e-15);
  // Either chip alone keeps the full drift.
  const auto one = f.fuse(c1, true, &c2, false);
  EXPECT_EQ(one.source, FusionSource::kChip1Only);
  EXPECT_NEAR(one.fused.gyro_rad_s.y(), true_gyro.y() + drift_gyro.y(), 1e-15);
  // The disagreement is the difference the drift makes on the opposed axes: ‖2·drift_yz‖.
  EXPECT_NEAR(out.gyro_disagreement_rad_s, 2.0 * Vec3(0, drift_gyro.y(), drift_gyro.z()).norm(), 1e-12);
  EXPECT_NEAR(out.accel_disagreement_m_s2, 2.0 * Vec3(0, drift_accel.y(), drift_accel.z()).norm(), 1e-12);
}

TEST(DualChipFusion, IndependentNoiseAveragesDown) {
  const DualChipFusion f{DualChipFusionConfig{}};
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.01);
  double s1 = 0.0, sf = 0.0;
  const int count = 20000;
  for (int k = 0; k < count; ++k) {
    ImuSi a, b;
    a.gyro_rad_s = Vec3(n(rng), n(rng), n(rng));
    b.gyro_rad_s = Vec3(n(rng), n(rng), n(rng));
    const auto o = f.fuse(a, true, &b, true);
    s1 += a.gyro_rad_s.squaredNorm();
    sf += o.fused.gyro_rad_s.squaredNorm();
  }
  EXPECT_NEAR(sf / s1, 0.5, 0.02);  // variance halves
}

TEST(DualChipFusion, ArbitraryMountingAndSingleChipAndChip2Only) {
  DualChipFusionConfig cfg;
  cfg.chip2_rotation_xyz_deg = {0.0, 0.0, 90.0};
  const DualChipFusion f{cfg};
  ImuSi c1, c2;
  c1.gyro_rad_s = Vec3(1, 0, 0);
  c2.gyro_rad_s = Vec3(0, -1, 0);  // chip 2 rotated 90° about z: its −y is chip 1's x
  EXPECT_NEAR((f.fuse(c1, true, &c2, true).fused.gyro_rad_s - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(f.fuse(c1, true, nullptr, false).source, FusionSource::kChip1Only);
  const auto o2 = f.fuse(c1, false, &c2, true);
  EXPECT_EQ(o2.source, FusionSource::kChip2Only);
  EXPECT_NEAR((o2.fused.gyro_rad_s - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(f.fuse(c1, false, nullptr, false).source, FusionSource::kNone);
}

}  // namespace
}  // namespace hesa::estimation

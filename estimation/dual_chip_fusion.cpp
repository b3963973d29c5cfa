#include "estimation/dual_chip_fusion.hpp"

#include <cmath>

#include "common/units.hpp"

namespace hesa::estimation {

Mat3 rotation_from_intrinsic_xyz_deg(const schema::Triple& xyz) noexcept {
  Mat3 r = (Eigen::AngleAxisd(deg_to_rad(xyz[0]), Vec3::UnitX()) *
            Eigen::AngleAxisd(deg_to_rad(xyz[1]), Vec3::UnitY()) *
            Eigen::AngleAxisd(deg_to_rad(xyz[2]), Vec3::UnitZ()))
               .toRotationMatrix();
  // Exact signs for right angles (cos 180° is not exactly −1 in floating point).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double& m = r(i, j);
      if (std::abs(m) < 1e-12) m = 0.0;
      if (std::abs(m - 1.0) < 1e-12) m = 1.0;
      if (std::abs(m + 1.0) < 1e-12) m = -1.0;
    }
  }
  return r;
}

void describe(schema::Section& s, DualChipFusionConfig& c) {
  s.triple("chip2_rotation_xyz_deg", c.chip2_rotation_xyz_deg, -180.0, 180.0,
           "mounting of chip 2 relative to chip 1: intrinsic rotations about x, y, z",
           schema::Triple{180.0, 0.0, 0.0});
}

DualChipFusion::DualChipFusion(const DualChipFusionConfig& c)
    : chip2_to_chip1_(rotation_from_intrinsic_xyz_deg(c.chip2_rotation_xyz_deg)) {
  // A signed permutation: each row holds one exact ±1 and two exact zeros.
  bool permutation = true;
  for (Eigen::Index i = 0; i < 3; ++i) {
    int ones = 0;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double m = chip2_to_chip1_(i, j);
      if (m == 1.0 || m == -1.0) {
        ++ones;
        axis_[static_cast<std::size_t>(i)] = j;
        sign_[static_cast<std::size_t>(i)] = m;
      } else if (m != 0.0) {
        permutation = false;
      }
    }
    permutation = permutation && ones == 1;
  }
  signed_permutation_ = permutation;
}

// rt-safe
FusionOutput DualChipFusion::fuse(const ImuSi& c1, bool use1, const ImuSi* c2,
                                  bool use2) const noexcept {
  FusionOutput out;
  const bool have2 = c2 != nullptr && use2;
  if (use1 && have2) {
    const Vec3 a2 = to_chip1(c2->accel_m_s2);
    const Vec3 g2 = to_chip1(c2->gyro_rad_s);
    out.fused.accel_m_s2 = 0.5 * (c1.accel_m_s2 + a2);
    out.fused.gyro_rad_s = 0.5 * (c1.gyro_rad_s + g2);
    out.fused.temperature_c = 0.5 * (c1.temperature_c + c2->temperature_c);
    out.accel_disagreement_m_s2 = (c1.accel_m_s2 - a2).norm();
    out.gyro_disagreement_rad_s = (c1.gyro_rad_s - g2).norm();
    out.source = FusionSource::kBoth;
  } else if (use1) {
    out.fused = c1;
    out.source = FusionSource::kChip1Only;
  } else if (have2) {
    out.fused.accel_m_s2 = to_chip1(c2->accel_m_s2);
    out.fused.gyro_rad_s = to_chip1(c2->gyro_rad_s);
    out.fused.temperature_c = c2->temperature_c;
    out.source = FusionSource::kChip2Only;
  }
  return out;
}

}  // namespace hesa::estimation

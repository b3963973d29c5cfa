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
  // Chip 2's zero-g tolerance seen along chip 1's axes (|M| per entry), plus chip 1's own.
  Vec3 chip_tolerance_m_s2;
  for (std::size_t i = 0; i < 3; ++i) {
    chip_tolerance_m_s2[static_cast<Eigen::Index>(i)] =
        kAccelZeroGToleranceG[i] * kStandardGravity_m_s2;
  }
  zero_g_tolerance_ = chip_tolerance_m_s2 + chip2_to_chip1_.cwiseAbs() * chip_tolerance_m_s2;
  signed_permutation_ = permutation;
  diagonal_ = permutation && axis_ == std::array<Eigen::Index, 3>{0, 1, 2};
  if (diagonal_) {
    for (std::size_t i = 0; i < 3; ++i) {
      sign6_[static_cast<Eigen::Index>(i)] = sign_[i];
      sign6_[static_cast<Eigen::Index>(i + 3)] = sign_[i];
    }
  }
}

}  // namespace hesa::estimation

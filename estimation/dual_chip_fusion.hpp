// Dual-chip common-mode fusion (thesis 2.2, eq. 2.22–2.25): chip 2 is mapped into chip 1's axes
// by its mounting rotation M and the two are averaged, fused = (chip1 + M·chip2)/2. With the
// default M = 180° about x, chip 2's y and z axes oppose chip 1's, so an error that both chips
// make along their OWN +y (or +z) axis (a temperature drift of the same sign, a common supply
// effect) cancels in the fused y and z: G = (G1 − G2)/2 (eq. 2.22). The per-device disagreement
// ‖chip1 − M·chip2‖ is published for the supervisor (S23).
#pragma once

#include <array>

#include "common/schema.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

struct DualChipFusionConfig {
  /// Rotation chip 2 → chip 1 as intrinsic rotations about x, y, z (R = Rx·Ry·Rz), degrees;
  /// the same convention as devices.<name>.chip2_rotation_xyz_deg of the device file.
  schema::Triple chip2_rotation_xyz_deg{180.0, 0.0, 0.0};
};

void describe(schema::Section& section, DualChipFusionConfig& config);

/// R = Rx(x)·Ry(y)·Rz(z) from degrees, with right-angle entries made exact.
Mat3 rotation_from_intrinsic_xyz_deg(const schema::Triple& xyz) noexcept;

/// Which chips contributed to a fused value.
enum class FusionSource : std::uint8_t { kBoth, kChip1Only, kChip2Only, kNone };

struct FusionOutput {
  ImuSi fused;  ///< chip 1's axes (the device axes)
  FusionSource source = FusionSource::kNone;
  double accel_disagreement_m_s2 = 0.0;  ///< ‖a1 − M·a2‖, 0 with fewer than two chips
  double gyro_disagreement_rad_s = 0.0;  ///< ‖g1 − M·g2‖
};

class DualChipFusion {
 public:
  explicit DualChipFusion(const DualChipFusionConfig& config);

  /// rt-safe. chip2 == nullptr for a single-chip device. A chip marked unusable (use1/use2
  /// false: non-finite, dead or stuck) is left out and the other passes through.
  FusionOutput fuse(const ImuSi& chip1, bool use1, const ImuSi* chip2, bool use2) const noexcept;

  const Mat3& chip2_to_chip1() const noexcept { return chip2_to_chip1_; }

 private:
  /// M·v, by index and sign when M is a signed permutation (every right-angle mounting, the
  /// default 180° about x included), else the full product.
  Vec3 to_chip1(const Vec3& v) const noexcept {
    if (!signed_permutation_) return chip2_to_chip1_ * v;
    return Vec3(sign_[0] * v[axis_[0]], sign_[1] * v[axis_[1]], sign_[2] * v[axis_[2]]);
  }

  Mat3 chip2_to_chip1_ = Mat3::Identity();
  bool signed_permutation_ = false;
  std::array<Eigen::Index, 3> axis_{0, 1, 2};
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
};

}  // namespace hesa::estimation

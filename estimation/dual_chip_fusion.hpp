// Dual-chip common-mode fusion (thesis 2.2, eq. 2.22–2.25): chip 2 is mapped into chip 1's axes
// by its mounting rotation M and the two are averaged, fused = (chip1 + M·chip2)/2. With the
// default M = 180° about x, chip 2's y and z axes oppose chip 1's, so an error that both chips
// make along their OWN +y (or +z) axis (a temperature drift of the same sign, a common supply
// effect) cancels in the fused y and z: G = (G1 − G2)/2 (eq. 2.22). The per-device disagreement
// ‖chip1 − M·chip2‖ is published for the supervisor (S23).
#pragma once

#include <array>
#include <cmath>

#include "common/double_pair.hpp"
#include "common/schema.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

/// MPU-6050 factory tolerances (Product Specification rev 3.4, table 6.2): zero-g output
/// ±50 mg on x and y, ±80 mg on z; initial sensitivity tolerance ±3 %.
inline constexpr std::array<double, 3> kAccelZeroGToleranceG{0.05, 0.05, 0.08};
inline constexpr double kAccelSensitivityTolerance = 0.03;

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
  double accel_disagreement_m_s2 = 0.0;  ///< ‖a1 − M·a2 − offset‖, 0 with fewer than two chips
  double gyro_disagreement_rad_s = 0.0;  ///< ‖g1 − M·g2 − offset‖
};

class DualChipFusion {
 public:
  explicit DualChipFusion(const DualChipFusionConfig& config);

  /// rt-safe. chip2 == nullptr for a single-chip device. A chip marked unusable (use1/use2
  /// false: non-finite, dead or stuck) is left out and the other passes through.
  FusionOutput fuse(const ImuSi& chip1, bool use1, const ImuSi* chip2, bool use2) const noexcept;
  /// rt-safe. The same on the channel arrays (temperatures given apart); always inlined: it
  /// runs for every device sample on the control thread, and inlined its result is not copied
  /// through memory.
  [[gnu::always_inline]] FusionOutput fuse(const ImuChannels& chip1, double temperature1_c,
                                           bool use1, const ImuChannels* chip2,
                                           double temperature2_c, bool use2) const noexcept;

  const Mat3& chip2_to_chip1() const noexcept { return chip2_to_chip1_; }

  /// The constant part of c1 − M·c2 measured while standing (the chips' zero-g offsets
  /// differ by up to ~0.1 g per axis on MPU-6050s), taken out of the disagreement: S23 then
  /// checks that the chips agree in what they measure, not in their factory offsets. Zero until
  /// set; the fused output is not changed by it.
  /// Also ends the factory-tolerance allowance below: the offset difference is now measured.
  void set_difference_offset(const ImuChannels& offset) noexcept {
    difference_offset_ = offset;
    factory_tolerance_ = false;
  }
  const ImuChannels& difference_offset() const noexcept { return difference_offset_; }

  /// While neither chip's offset is known (no calibration file, standing calibration not done),
  /// the accelerometer difference is judged beyond what the chips' factory tolerances explain:
  /// per axis, |a1 − M·a2| less (zero-g tolerance of chip 1 + |M|·that of chip 2 + the
  /// sensitivity tolerance × (|a1| + |M·a2|)), floored at 0. A dead chip (zeros: the full
  /// gravity, 9.8 m/s², against a ~1.3 m/s² allowance on the vertical axis) still disagrees.
  void set_factory_tolerance(bool on) noexcept { factory_tolerance_ = on; }
  bool factory_tolerance() const noexcept { return factory_tolerance_; }
  /// The zero-g part of that allowance per chip-1 axis, m/s² (MPU-6050 datasheet).
  const Vec3& zero_g_difference_tolerance_m_s2() const noexcept { return zero_g_tolerance_; }

 private:
  /// M·v, by index and sign when M is a signed permutation (every right-angle mounting, the
  /// default 180° about x included), else the full product.
  [[gnu::always_inline]] ImuChannels to_chip1(const ImuChannels& v) const noexcept {
    if (diagonal_) return v * sign6_;  // the default 180° about x: (1, −1, −1) twice, packed
    ImuChannels out;
    if (signed_permutation_) {
      for (Eigen::Index i = 0; i < 3; ++i) {
        const auto k = static_cast<std::size_t>(i);
        out[i] = sign_[k] * v[axis_[k]];
        out[i + 3] = sign_[k] * v[axis_[k] + 3];
      }
      return out;
    }
    out.head<3>() = (chip2_to_chip1_ * v.head<3>().matrix()).array();
    out.tail<3>() = (chip2_to_chip1_ * v.tail<3>().matrix()).array();
    return out;
  }

  Mat3 chip2_to_chip1_ = Mat3::Identity();
  ImuChannels difference_offset_ = ImuChannels::Zero();
  bool factory_tolerance_ = false;
  Vec3 zero_g_tolerance_ = Vec3::Zero();  ///< set in the constructor from the mounting
  bool signed_permutation_ = false;
  std::array<Eigen::Index, 3> axis_{0, 1, 2};
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
  bool diagonal_ = false;  ///< a signed permutation that keeps every axis (signs only)
  ImuChannels sign6_ = ImuChannels::Ones();
};

// rt-safe
inline FusionOutput DualChipFusion::fuse(const ImuChannels& c1, double t1, bool use1,
                                         const ImuChannels* c2, double t2,
                                         bool use2) const noexcept {
  FusionOutput out;
  const bool have2 = c2 != nullptr && use2;
  if (use1 && have2) {
    const ImuChannels m2 = to_chip1(*c2);
    out.fused = to_imu_si(0.5 * (c1 + m2), 0.5 * (t1 + t2));
    // ‖a1 − M·a2‖ and ‖g1 − M·g2‖ side by side, summed (x² + y²) + z² as before: the squares'
    // pairs (ax ay) (az gx) (gy gz) regrouped as (ax gx) (ay gy) (az gz), one square root pair.
    ImuChannels d = c1 - m2 - difference_offset_;
    if (factory_tolerance_) {
      const Eigen::Array3d allowance =
          zero_g_tolerance_.array() +
          kAccelSensitivityTolerance * (c1.head<3>().abs() + m2.head<3>().abs());
      d.head<3>() = (d.head<3>().abs() - allowance).max(0.0);
    }
    d = d.square();
    const DoublePair p0 = load_pair(d.data()), p1 = load_pair(d.data() + 2),
                     p2 = load_pair(d.data() + 4);
    const DoublePair xs = __builtin_shufflevector(p0, p1, 0, 3);
    const DoublePair ys = __builtin_shufflevector(p0, p2, 1, 2);
    const DoublePair zs = __builtin_shufflevector(p1, p2, 0, 3);
    const DoublePair norms = sqrt_pair((xs + ys) + zs);
    out.accel_disagreement_m_s2 = norms[0];
    out.gyro_disagreement_rad_s = norms[1];
    out.source = FusionSource::kBoth;
  } else if (use1) {
    out.fused = to_imu_si(c1, t1);
    out.source = FusionSource::kChip1Only;
  } else if (have2) {
    out.fused = to_imu_si(to_chip1(*c2), t2);
    out.source = FusionSource::kChip2Only;
  }
  return out;
}

// rt-safe
inline FusionOutput DualChipFusion::fuse(const ImuSi& c1, bool use1, const ImuSi* c2,
                                         bool use2) const noexcept {
  const ImuChannels x1 = to_channels(c1);
  if (c2 == nullptr) return fuse(x1, c1.temperature_c, use1, nullptr, 0.0, use2);
  const ImuChannels x2 = to_channels(*c2);
  return fuse(x1, c1.temperature_c, use1, &x2, c2->temperature_c, use2);
}

}  // namespace hesa::estimation

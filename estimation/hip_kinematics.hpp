// Kinematic chain torso → thigh and the hip angles (thesis 3.1.1, REFERENCE.md §1).
//
// R_rel = R_torso⁻¹ · Rz_w(δ) · R_thigh (segment → world rotations), decomposed intrinsic Z-X-Y:
// right hip R_rel = Rz(flex)·Rx(add)·Ry(rot); left hip R_rel = Rz(flex)·Rx(−add)·Ry(−rot).
// δ is the thigh's heading offset about the world vertical: each device's orientation filter
// has its own arbitrary heading and, without a magnetometer, the relative heading of torso and
// thigh is not observable and drifts with the residual gyro bias. δ is set so that the
// internal rotation is zero in the standing pose, and then held by a kinematic constraint: the
// hip's internal/external rotation has a limited range (thesis 1.3) and averages near zero in
// gait, so δ is pulled to cancel the measured rotation with time constant τ
// (heading_time_constant_s, default 10 s: a drift of r °/s leaves a steady error of r·τ, 1° for
// 0.1 °/s, while gait rotation at ~1 Hz passes with gain 0.9987), and the rotation is hard-bounded
// to ±rotation_limit_deg by moving δ immediately when it is exceeded.
//
// The flexion velocity comes from the gyroscopes: the relative angular velocity in the torso
// frame ω = R_torsoᵀ(Rz(δ)·ω_thigh − ω_torso) is solved for the Z-X-Y angle rates
// ω = ḟ·e_z + ȧ·Rz(f)·e_x + ṙ·Rz(f)Rx(a)·e_y (exact, no differentiation of angles).
#pragma once

#include "common/body.hpp"
#include "common/math_types.hpp"
#include "common/schema.hpp"

namespace hesa::estimation {

struct HipKinematicsConfig {
  double heading_time_constant_s = 10.0;  ///< τ of the internal-rotation constraint
  double rotation_limit_deg = 30.0;       ///< hard bound of |internal rotation|
  bool constraint_enabled = true;
};

void describe(schema::Section& section, HipKinematicsConfig& config);

struct HipAngles {
  double flexion_rad = 0.0;
  double adduction_rad = 0.0;
  double internal_rotation_rad = 0.0;
};

/// Geometric intrinsic Z-X-Y angles of a rotation (no side mirroring): R = Rz(z)Rx(x)Ry(y).
struct ZxyAngles {
  double z_rad = 0.0, x_rad = 0.0, y_rad = 0.0;
};
ZxyAngles decompose_zxy(const Mat3& r) noexcept;
Mat3 compose_zxy(const ZxyAngles& a) noexcept;
/// Clinical hip angles of R_rel for a side (left mirrored).
HipAngles hip_angles_from_relative(const Mat3& relative, Side side) noexcept;
Mat3 relative_from_hip_angles(const HipAngles& angles, Side side) noexcept;

struct HipKinematicsState {
  HipAngles angles;
  double flexion_velocity_rad_s = 0.0;
  double heading_offset_rad = 0.0;  ///< δ
  bool valid = false;
};

class HipKinematics {
 public:
  HipKinematics(const HipKinematicsConfig& config, Side side);

  /// Sets δ so that the internal rotation is zero for these segment orientations (standing
  /// pose, or the end of the walking-only alignment). rt-safe.
  void reset_heading(const Quat& torso_to_world, const Quat& thigh_to_world) noexcept;

  /// rt-safe. Segment → world orientations and world-frame angular velocities of both
  /// segments; dt_s for the constraint. Non-finite inputs leave the last values, valid=false.
  void update(const Quat& torso_to_world, const Vec3& torso_rate_world_rad_s,
              const Quat& thigh_to_world, const Vec3& thigh_rate_world_rad_s,
              double dt_s) noexcept;

  const HipKinematicsState& state() const noexcept { return state_; }
  void set_state(const HipKinematicsState& s) noexcept { state_ = s; }

 private:
  HipKinematicsConfig config_;
  Side side_;
  double rotation_limit_rad_ = 0.5;
  HipKinematicsState state_;
};

}  // namespace hesa::estimation

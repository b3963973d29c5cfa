#include "estimation/hip_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "common/units.hpp"

namespace hesa::estimation {

void describe(schema::Section& s, HipKinematicsConfig& c) {
  s.real("heading_time_constant_s", c.heading_time_constant_s, 0.5, 600.0,
         "time constant of the internal-rotation constraint that bounds the heading drift", 10.0);
  s.real("rotation_limit_deg", c.rotation_limit_deg, 5.0, 60.0,
         "hard bound of the hip internal/external rotation", 30.0);
  s.boolean("constraint_enabled", c.constraint_enabled,
            "bound the relative heading drift by the rotation constraint", true);
}

namespace {
Mat3 rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
}  // namespace

// rt-safe
ZxyAngles decompose_zxy(const Mat3& r) noexcept {
  // R = Rz(z)Rx(x)Ry(y): R21 = sin x, R20 = −cos x sin y, R22 = cos x cos y,
  // R01 = −sin z cos x, R11 = cos z cos x.
  ZxyAngles a;
  a.x_rad = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  a.y_rad = std::atan2(-r(2, 0), r(2, 2));
  a.z_rad = std::atan2(-r(0, 1), r(1, 1));
  return a;
}

Mat3 compose_zxy(const ZxyAngles& a) noexcept { return rz(a.z_rad) * rx(a.x_rad) * ry(a.y_rad); }

// rt-safe
HipAngles hip_angles_from_relative(const Mat3& rel, Side side) noexcept {
  const ZxyAngles g = decompose_zxy(rel);
  const double sign = side == Side::kRight ? 1.0 : -1.0;
  return {g.z_rad, sign * g.x_rad, sign * g.y_rad};
}

Mat3 relative_from_hip_angles(const HipAngles& h, Side side) noexcept {
  const double sign = side == Side::kRight ? 1.0 : -1.0;
  return compose_zxy({h.flexion_rad, sign * h.adduction_rad, sign * h.internal_rotation_rad});
}

HipKinematics::HipKinematics(const HipKinematicsConfig& c, Side side) : config_(c), side_(side) {
  if (!(c.heading_time_constant_s > 0.0)) {
    throw std::invalid_argument("hips.heading_time_constant_s must be > 0");
  }
  rotation_limit_rad_ = deg_to_rad(c.rotation_limit_deg);
}

// rt-safe
void HipKinematics::reset_heading(const Quat& torso, const Quat& thigh) noexcept {
  double delta = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Mat3 rel = torso.toRotationMatrix().transpose() * rz(delta) * thigh.toRotationMatrix();
    delta -= decompose_zxy(rel).y_rad;
  }
  if (std::isfinite(delta)) state_.heading_offset_rad = std::remainder(delta, 2.0 * kPi);
}

// rt-safe
void HipKinematics::update(const Quat& torso, const Vec3& torso_rate, const Quat& thigh,
                           const Vec3& thigh_rate, double dt_s) noexcept {
  if (!torso.coeffs().allFinite() || !thigh.coeffs().allFinite() || !torso_rate.allFinite() ||
      !thigh_rate.allFinite() || !std::isfinite(dt_s) || dt_s < 0.0) {
    state_.valid = false;
    return;
  }
  const Mat3 rt = torso.toRotationMatrix();
  Mat3 heading = rz(state_.heading_offset_rad);
  Mat3 rel = rt.transpose() * heading * thigh.toRotationMatrix();
  ZxyAngles g = decompose_zxy(rel);
  if (config_.constraint_enabled) {
    // Soft pull of the geometric rotation towards 0, then the hard bound.
    double d = -g.y_rad * std::min(1.0, dt_s / config_.heading_time_constant_s);
    const double after = g.y_rad + d;
    if (after > rotation_limit_rad_) d -= after - rotation_limit_rad_;
    if (after < -rotation_limit_rad_) d -= after + rotation_limit_rad_;
    if (d != 0.0) {
      state_.heading_offset_rad = std::remainder(state_.heading_offset_rad + d, 2.0 * kPi);
      heading = rz(state_.heading_offset_rad);
      rel = rt.transpose() * heading * thigh.toRotationMatrix();
      g = decompose_zxy(rel);
    }
  }
  // Angle rates from the gyroscopes.
  const Vec3 w = rt.transpose() * (heading * thigh_rate - torso_rate);
  Mat3 basis;
  basis.col(0) = Vec3::UnitZ();
  basis.col(1) = rz(g.z_rad) * Vec3::UnitX();
  basis.col(2) = rz(g.z_rad) * rx(g.x_rad) * Vec3::UnitY();
  double flex_rate = w.z();
  if (std::abs(std::cos(g.x_rad)) > 1e-3) {
    const Vec3 rates = basis.partialPivLu().solve(w);
    flex_rate = rates.x();
  }
  const double sign = side_ == Side::kRight ? 1.0 : -1.0;
  const HipAngles h{g.z_rad, sign * g.x_rad, sign * g.y_rad};
  if (!std::isfinite(h.flexion_rad) || !std::isfinite(h.adduction_rad) ||
      !std::isfinite(h.internal_rotation_rad) || !std::isfinite(flex_rate)) {
    state_.valid = false;
    return;
  }
  state_.angles = h;
  state_.flexion_velocity_rad_s = flex_rate;
  state_.valid = true;
}

}  // namespace hesa::estimation

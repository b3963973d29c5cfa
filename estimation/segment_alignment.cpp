#include "estimation/segment_alignment.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "common/units.hpp"
#include "estimation/dual_chip_fusion.hpp"

namespace hesa::estimation {

void describe(schema::Section& s, SegmentAlignmentConfig& c) {
  s.triple("nominal_rotation_xyz_deg", c.nominal_rotation_xyz_deg, -180.0, 180.0,
           "nominal segment -> sensor mounting: intrinsic rotations about x, y, z",
           schema::Triple{0.0, 0.0, 0.0});
  s.boolean("learn_flexion_axis", c.learn_flexion_axis,
            "learn the flexion axis from the first strides (default: thighs yes, torso no)",
            c.learn_flexion_axis);
  s.real("learning_motion_s", c.learning_motion_s, 1.0, 120.0,
         "moving time the first strides must provide", 8.0);
  s.real("motion_threshold_rad_s", c.motion_threshold_rad_s, 0.05, 5.0,
         "gyro norm above which a sample counts as walking motion", 0.5);
  s.real("min_axis_share", c.min_axis_share, 0.34, 1.0,
         "principal rotation axis share of the gyro energy needed to accept the axis", 0.6);
}

SegmentAlignment::SegmentAlignment(const SegmentAlignmentConfig& c) : config_(c) {
  nominal_ = rotation_from_intrinsic_xyz_deg(c.nominal_rotation_xyz_deg);
  if (!(c.learning_motion_s > 0.0)) {
    throw std::invalid_argument("alignment.learning_motion_s must be > 0");
  }
  state_.vertical_in_sensor = nominal_.col(1);
  state_.flexion_axis_in_sensor = nominal_.col(2);
  state_.segment_to_sensor = Quat(nominal_);
}

// rt-safe
void SegmentAlignment::rebuild() noexcept {
  const Vec3 y = state_.vertical_in_sensor;
  Vec3 x;
  if (state_.flexion_axis_known) {
    Vec3 z = state_.flexion_axis_in_sensor - state_.flexion_axis_in_sensor.dot(y) * y;
    z.normalize();
    x = y.cross(z);
  } else {
    x = nominal_.col(0) - nominal_.col(0).dot(y) * y;
    if (x.norm() < 0.3) {
      // Nominal anterior axis nearly vertical: take the sensor axis most perpendicular to y.
      int best = 0;
      for (int i = 1; i < 3; ++i) {
        if (std::abs(y[i]) < std::abs(y[best])) best = i;
      }
      x = Vec3::Unit(best) - y[best] * y;
    }
    x.normalize();
  }
  const Vec3 z = x.cross(y);
  Mat3 a;
  a.col(0) = x;
  a.col(1) = y;
  a.col(2) = z;
  state_.segment_to_sensor = Quat(a).normalized();
}

// rt-safe
void SegmentAlignment::set_vertical(const Vec3& g) noexcept {
  if (!g.allFinite() || g.norm() < 1e-6) return;
  state_.vertical_in_sensor = g.normalized();
  state_.vertical_known = true;
  if (state_.flexion_axis_known &&
      std::abs(state_.flexion_axis_in_sensor.dot(state_.vertical_in_sensor)) > 0.5) {
    state_.flexion_axis_known = false;
  }
  rebuild();
}

void SegmentAlignment::begin_learning() noexcept {
  state_.gyro_moment2.setZero();
  for (auto& a : state_.gyro_moment3) {
    for (auto& b : a) {
      for (double& c : b) c = 0.0;
    }
  }
  state_.up_sum.setZero();
  state_.up_count = 0.0;
  state_.up_time_s = 0.0;
  state_.motion_time_s = 0.0;
}

bool SegmentAlignment::learning_complete() const noexcept {
  return state_.vertical_known && (!config_.learn_flexion_axis || state_.flexion_axis_known);
}

// rt-safe
bool SegmentAlignment::update_walking(const Vec3& w, const Vec3& up, double dt,
                                      bool learn_vertical) noexcept {
  if (learning_complete() || !w.allFinite() || !up.allFinite() || !(dt > 0.0)) return false;
  if (learn_vertical) {
    state_.up_sum += up;
    state_.up_count += 1.0;
    state_.up_time_s += dt;
  }
  if (!config_.learn_flexion_axis) {
    // No axis to learn (torso): the vertical needs time, not motion.
    if (!learn_vertical || state_.up_time_s < config_.learning_motion_s) return false;
    state_.vertical_in_sensor = state_.up_sum.normalized();
    state_.vertical_known = true;
    rebuild();
    return true;
  }
  if (w.norm() < config_.motion_threshold_rad_s) return false;
  state_.gyro_moment2 += w * w.transpose();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) state_.gyro_moment3[i][j][k] += w[i] * w[j] * w[k];
    }
  }
  state_.motion_time_s += dt;
  if (state_.motion_time_s < config_.learning_motion_s) return false;

  if (learn_vertical && state_.up_count > 0.0) {
    state_.vertical_in_sensor = state_.up_sum.normalized();
    state_.vertical_known = true;
  }
  if (!state_.vertical_known) return false;
  if (config_.learn_flexion_axis) {
    const Vec3 y = state_.vertical_in_sensor;
    // Second moment of the rate perpendicular to the vertical.
    const Mat3 p = Mat3::Identity() - y * y.transpose();
    const Mat3 m = p * state_.gyro_moment2 * p;
    Eigen::SelfAdjointEigenSolver<Mat3> eig(m);
    const double trace = eig.eigenvalues().sum();
    state_.axis_share = trace > 0.0 ? eig.eigenvalues()(2) / trace : 0.0;
    if (state_.axis_share < config_.min_axis_share) {
      begin_learning();  // no dominant axis: try again on the next strides
      return false;
    }
    Vec3 z = eig.eigenvectors().col(2).normalized();
    double skew = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) skew += state_.gyro_moment3[i][j][k] * z[i] * z[j] * z[k];
      }
    }
    if (skew < 0.0) z = -z;
    state_.flexion_axis_in_sensor = z;
    state_.flexion_axis_known = true;
  }
  rebuild();
  return true;
}

}  // namespace hesa::estimation

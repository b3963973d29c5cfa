#include "estimation/static_bias_calibrator.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace hesa::estimation {

void describe(schema::Section& s, StaticBiasConfig& c) {
  s.real("min_duration_s", c.min_duration_s, 0.2, 60.0,
         "still time needed for a calibration pose", 2.0);
  s.real("gravity_m_s2", c.gravity_m_s2, 9.7, 9.9, "local gravity", 9.80665);
}

StaticBiasCalibrator::StaticBiasCalibrator(const StaticBiasConfig& config) : config_(config) {
  if (!(config.min_duration_s > 0.0)) {
    throw std::invalid_argument("static_bias.min_duration_s must be > 0");
  }
}

// rt-safe
void StaticBiasCalibrator::add(const ImuSi& x, double dt_s) noexcept {
  if (!x.accel_m_s2.allFinite() || !x.gyro_rad_s.allFinite() || !(dt_s > 0.0)) return;
  accel_sum_ += x.accel_m_s2;
  gyro_sum_ += x.gyro_rad_s;
  count_ += 1.0;
  duration_s_ += dt_s;
}

// rt-safe
bool StaticBiasCalibrator::finish_pose() noexcept {
  const bool ok = duration_s_ >= config_.min_duration_s && count_ > 0.0 && pose_count_ < kMaxPoses;
  if (ok) {
    accel_means_[pose_count_] = accel_sum_ / count_;
    gyro_means_[pose_count_] = gyro_sum_ / count_;
    weights_[pose_count_] = count_;
    ++pose_count_;
  }
  discard_pose();
  return ok;
}

// rt-safe
void StaticBiasCalibrator::discard_pose() noexcept {
  accel_sum_.setZero();
  gyro_sum_.setZero();
  count_ = 0.0;
  duration_s_ = 0.0;
}

void StaticBiasCalibrator::reset() noexcept {
  discard_pose();
  pose_count_ = 0;
}

// rt-safe
StaticBiasResult StaticBiasCalibrator::solve() const noexcept {
  StaticBiasResult r;
  r.pose_count = pose_count_;
  if (pose_count_ == 0) return r;
  const double g = config_.gravity_m_s2;
  Vec3 gyro = Vec3::Zero();
  double w = 0.0;
  for (std::size_t i = 0; i < pose_count_; ++i) {
    gyro += weights_[i] * gyro_means_[i];
    w += weights_[i];
  }
  r.bias.gyro_rad_s = gyro / w;
  const Vec3 last = accel_means_[pose_count_ - 1];
  if (!(last.norm() > 0.5 * g)) return r;  // not a still pose under gravity: refuse
  r.gravity_direction_in_sensor = last.normalized();

  // Spread of the pose directions: the smallest eigenvalue of Σ u uᵀ tells whether all three
  // axes are excited.
  Mat3 spread = Mat3::Zero();
  for (std::size_t i = 0; i < pose_count_; ++i) {
    const Vec3 u = accel_means_[i].normalized();
    spread += u * u.transpose();
  }
  spread /= static_cast<double>(pose_count_);
  const double min_eig = Eigen::SelfAdjointEigenSolver<Mat3>(spread).eigenvalues()(0);
  if (pose_count_ >= 4 && min_eig > 0.05) {
    Vec3 b = Vec3::Zero();
    for (int it = 0; it < 20; ++it) {
      Mat3 jtj = Mat3::Zero();
      Vec3 jtr = Vec3::Zero();
      for (std::size_t i = 0; i < pose_count_; ++i) {
        const Vec3 d = accel_means_[i] - b;
        const double n = d.norm();
        const Vec3 jrow = -d / n;  // ∂(‖m − b‖ − g)/∂b
        jtj += jrow * jrow.transpose();
        jtr += jrow * (n - g);
      }
      const Vec3 step = jtj.ldlt().solve(-jtr);
      b += step;
      if (step.norm() < 1e-9) break;
    }
    double ss = 0.0;
    for (std::size_t i = 0; i < pose_count_; ++i) {
      const double e = (accel_means_[i] - b).norm() - g;
      ss += e * e;
    }
    r.bias.accel_m_s2 = b;
    r.accel_method = AccelBiasMethod::kSphereFit;
    r.accel_residual_m_s2 = std::sqrt(ss / static_cast<double>(pose_count_));
  } else {
    // Along gravity only, averaged over the poses' own gravity directions.
    Vec3 b = Vec3::Zero();
    for (std::size_t i = 0; i < pose_count_; ++i) {
      const Vec3& m = accel_means_[i];
      b += weights_[i] * (m.norm() - g) * m.normalized();
    }
    r.bias.accel_m_s2 = b / w;
    r.accel_method = AccelBiasMethod::kAlongGravity;
  }
  r.valid = r.bias.accel_m_s2.allFinite() && r.bias.gyro_rad_s.allFinite();
  return r;
}

}  // namespace hesa::estimation

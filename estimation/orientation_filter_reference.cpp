#include "estimation/orientation_filter_reference.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hesa::estimation {

namespace {

constexpr std::uint32_t bit(OrientationFlag f) noexcept { return static_cast<std::uint32_t>(f); }

/// First-order low-pass coefficient α = dt / (τ + dt).
double alpha(double dt_s, double tau_s) { return dt_s / (tau_s + dt_s); }

/// Second-order Butterworth low-pass, cut-off 1/(2π τ), bilinear transform with prewarping.
struct Butterworth {
  double b0, b1, b2, a1, a2;
};
Butterworth butterworth(double dt_s, double tau_s) {
  const double k = std::tan(dt_s / (2.0 * tau_s));
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm;
  return {b0, 2.0 * b0, b0, 2.0 * (k * k - 1.0) * norm, (1.0 - std::sqrt(2.0) * k + k * k) * norm};
}

bool finite(const Vec3& v) { return v.allFinite(); }
bool finite(const Quat& q) { return q.coeffs().allFinite(); }

}  // namespace

OrientationFilterReference::OrientationFilterReference(const OrientationFilterConfig& config)
    : config_(config) {
  validate(config_);
}

void OrientationFilterReference::set_gyro_bias(const Vec3& bias_rad_s) noexcept {
  state_.gyro_bias_rad_s = bias_rad_s;
  state_.rest_gyro_bias_rad_s = bias_rad_s;
  state_.motion_bias_step_rad_s.setZero();
}

void OrientationFilterReference::update(const Vec3& gyro, const Vec3& accel, double dt) noexcept {
  const OrientationFilterConfig& c = config_;
  OrientationFilterState& s = state_;
  std::uint32_t flags = s.initialised ? 0u : bit(OrientationFlag::kNotInitialised);

  // 1. Input checks.
  if (!finite(gyro) || !finite(accel)) {
    s.flags = flags | bit(OrientationFlag::kInputNonFinite);
    ++s.ignored_samples;
    return;
  }
  const bool first = !s.initialised;
  const bool dt_valid = std::isfinite(dt) && dt > 0.0 && dt <= c.max_time_step_s;
  if (!dt_valid) {
    if (!first) {
      s.flags = flags | bit(OrientationFlag::kBadTimeStep);
      ++s.ignored_samples;
      return;
    }
    dt = c.nominal_time_step_s;
  }
  if (c.gyro_saturation_rad_s > 0.0 && gyro.cwiseAbs().maxCoeff() >= c.gyro_saturation_rad_s) {
    flags |= bit(OrientationFlag::kGyroSaturated);
  }

  // Accelerometer trust: an envelope of | |a| − g | mapped to a weight 1 … 0.
  const double deviation = std::abs(accel.norm() - kStandardGravity_m_s2);
  double envelope = deviation;
  if (!first) {
    const double tau = deviation > s.accel_deviation_lowpass_m_s2
                           ? c.accel_trust_attack_time_constant_s
                           : c.accel_trust_time_constant_s;
    envelope = s.accel_deviation_lowpass_m_s2 +
               alpha(dt, tau) * (deviation - s.accel_deviation_lowpass_m_s2);
  }
  double weight = 1.0;
  if (envelope > c.accel_trust_full_m_s2) {
    weight = std::clamp(
        (c.accel_trust_zero_m_s2 - envelope) / (c.accel_trust_zero_m_s2 - c.accel_trust_full_m_s2),
        0.0, 1.0);
    flags |= bit(OrientationFlag::kAccelDistrusted);
  }
  if (c.accel_saturation_m_s2 > 0.0 && accel.cwiseAbs().maxCoeff() >= c.accel_saturation_m_s2) {
    flags |= bit(OrientationFlag::kAccelSaturated);
    weight = 0.0;
  }

  // 2. Rest detector; at rest the bias follows the gyro.
  Vec3 gyro_lp = gyro, accel_lp = accel;
  double gyro_dev_sq = 0.0, accel_dev_sq = 0.0, rest_elapsed = 0.0;
  if (!first) {
    const double a = alpha(dt, c.rest_filter_time_constant_s);
    gyro_lp = s.rest_gyro_lowpass_rad_s + a * (gyro - s.rest_gyro_lowpass_rad_s);
    accel_lp = s.rest_accel_lowpass_m_s2 + a * (accel - s.rest_accel_lowpass_m_s2);
    const double gyro_sq = (gyro - gyro_lp).squaredNorm();
    gyro_dev_sq = s.rest_gyro_deviation_sq + a * (gyro_sq - s.rest_gyro_deviation_sq);
    accel_dev_sq = s.rest_accel_deviation_sq +
                   a * ((accel - accel_lp).squaredNorm() - s.rest_accel_deviation_sq);
    const double limit_sq = c.rest_gyro_threshold_rad_s * c.rest_gyro_threshold_rad_s;
    const bool still = gyro_sq < limit_sq && gyro_dev_sq < limit_sq &&
                       accel_dev_sq < c.rest_accel_threshold_m_s2 * c.rest_accel_threshold_m_s2 &&
                       gyro_lp.cwiseAbs().maxCoeff() < c.rest_gyro_bias_max_rad_s &&
                       !has_flag(flags, OrientationFlag::kGyroSaturated);
    rest_elapsed = still ? s.rest_elapsed_s + dt : 0.0;
  }
  const bool at_rest = rest_elapsed >= c.rest_min_time_s;
  Vec3 bias = s.gyro_bias_rad_s;
  Vec3 rest_bias = s.rest_gyro_bias_rad_s;
  if (at_rest) {
    bias += alpha(dt, c.bias_time_constant_s) * (gyro - bias);
    rest_bias = bias;
  }

  // 3. Strapdown integration: q_SI ← q_SI ⊗ exp((ω − b) dt / 2), renormalised.
  Quat q_si = s.sensor_to_inertial;
  if (!first) {
    const Vec3 rate = gyro - bias;
    const double h = 0.5 * dt * rate.norm();
    const double sinc = h > 0.0 ? std::sin(h) / h : 1.0;
    const Vec3 v = 0.5 * dt * sinc * rate;
    q_si = q_si * Quat(std::cos(h), v.x(), v.y(), v.z());
  }
  const double q_si_norm = q_si.norm();
  const double norm_error = std::abs(q_si_norm - 1.0);
  if (norm_error > c.norm_error_limit) flags |= bit(OrientationFlag::kNormError);
  if (q_si_norm > 0.0) q_si.coeffs() /= q_si_norm;

  // 4. Gravity in the inertial frame: the specific force rotated into I, low-passed.
  const Vec3 accel_i = q_si * accel;
  Vec3 lowpass = s.accel_lowpass_in_inertial_m_s2;
  Vec3 memory1 = s.accel_filter_memory1;
  Vec3 memory2 = s.accel_filter_memory2;
  double init_elapsed = s.init_elapsed_s;
  std::uint64_t init_samples = s.init_samples;
  const Butterworth f = butterworth(dt, c.accel_time_constant_s);
  const bool initialising = first || init_elapsed < c.init_time_s;
  if (initialising) {
    // Initialisation from gravity: the running mean of the trusted samples, the filter held in
    // its steady state at that mean.
    if (first) {
      lowpass = accel_i;
      init_elapsed = 0.0;
      init_samples = weight > 0.0 ? 1 : 0;
    } else {
      if (weight > 0.0) {
        ++init_samples;
        lowpass += (accel_i - lowpass) / static_cast<double>(init_samples);
      }
      init_elapsed += dt;
    }
    memory1 = Vec3::Zero();
    memory2 = Vec3::Zero();
  } else if (weight > 0.0) {  // weight 0: the low-pass holds its output
    // The Butterworth's transposed direct form II, written for the increment of the output:
    // y ← y + Δ, Δ = b0 (x − y) + p1, p1 ← b1 (x − y) − (b2 − a2) Δ + p2, p2 ← b2 (x − y).
    const Vec3 input = weight * accel_i + (1.0 - weight) * lowpass;
    const Vec3 increment = f.b0 * (input - lowpass) + memory1;
    lowpass += increment;
    memory1 = f.b1 * (input - lowpass) - (f.b2 - f.a2) * increment + memory2;
    memory2 = f.b2 * (input - lowpass);
  }

  // 5. Tilt correction: the smallest rotation taking the low-pass, seen in the world, onto +z.
  Quat q_iw = s.inertial_to_world;
  const double gravity = lowpass.norm();
  Vec3 correction_w = Vec3::Zero();  // sine of the correction angle times its axis (world)
  if (gravity > 1e-6) {
    const Vec3 u = q_iw * lowpass;
    if (gravity + u.z() > 2e-12 * gravity) {
      // (L + u_z, u × z) is that rotation, unnormalised.
      const Quat turn(gravity + u.z(), u.y(), -u.x(), 0.0);
      q_iw = turn * q_iw;
      correction_w = Vec3(u.y(), -u.x(), 0.0) / gravity;
    } else {  // upside down: a half turn about x
      q_iw = Quat(0.0, 1.0, 0.0, 0.0) * q_iw;
    }
  }
  q_iw.normalize();
  const Quat q_sw = q_iw * q_si;

  // 6. Gyro bias in motion: the tilt correction, seen in the sensor frame, is the horizontal
  // part of the bias error per sample; the bias integrates it (time constant τ_m), bounded
  // around the last rest estimate. Each increment is added one sample after it is found.
  Vec3 bias_step = Vec3::Zero();
  if (!at_rest && !initialising && c.motion_bias_time_constant_s > 0.0) {
    const Vec3 limit = Vec3::Constant(c.motion_bias_limit_rad_s);
    bias =
        rest_bias + (bias + s.motion_bias_step_rad_s - rest_bias).cwiseMax(-limit).cwiseMin(limit);
    bias_step = -(q_sw.conjugate() * correction_w) / c.motion_bias_time_constant_s;
  }

  // 7. Commit only if every new state value is finite.
  if (!finite(q_sw) || !finite(q_si) || !finite(q_iw) || !finite(bias) || !finite(bias_step) ||
      !finite(lowpass) || !finite(memory1) || !finite(memory2) || !finite(gyro_lp) ||
      !finite(accel_lp) || !std::isfinite(gyro_dev_sq + accel_dev_sq + envelope)) {
    s.flags = flags | bit(OrientationFlag::kStateNonFinite);
    ++s.ignored_samples;
    return;
  }
  if (init_elapsed < c.init_time_s) {
    flags |= bit(OrientationFlag::kInitialising);
  } else if (std::abs(gravity - kStandardGravity_m_s2) > c.gravity_plausible_deviation_m_s2) {
    flags |= bit(OrientationFlag::kGravityImplausible);
  }
  flags &= ~bit(OrientationFlag::kNotInitialised);
  s.sensor_to_world = q_sw;
  s.gyro_bias_rad_s = bias;
  s.rest_gyro_bias_rad_s = rest_bias;
  s.motion_bias_step_rad_s = bias_step;
  s.at_rest = at_rest;
  s.initialised = true;
  s.flags = flags;
  s.accel_weight = weight;
  s.gravity_lowpass_m_s2 = gravity;
  s.norm_error = norm_error;
  ++s.accepted_samples;
  s.sensor_to_inertial = q_si;
  s.inertial_to_world = q_iw;
  s.accel_lowpass_in_inertial_m_s2 = lowpass;
  s.accel_filter_memory1 = memory1;
  s.accel_filter_memory2 = memory2;
  s.init_elapsed_s = init_elapsed;
  s.init_samples = init_samples;
  s.rest_gyro_lowpass_rad_s = gyro_lp;
  s.rest_accel_lowpass_m_s2 = accel_lp;
  s.rest_gyro_deviation_sq = gyro_dev_sq;
  s.rest_accel_deviation_sq = accel_dev_sq;
  s.rest_elapsed_s = rest_elapsed;
  s.accel_deviation_lowpass_m_s2 = envelope;
}

}  // namespace hesa::estimation

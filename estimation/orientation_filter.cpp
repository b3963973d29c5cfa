#include "estimation/orientation_filter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/units.hpp"

namespace hesa::estimation {

namespace {

/// The one field list of OrientationFilterConfig: describe() and validate() both read it.
struct RealKey {
  const char* key;
  double OrientationFilterConfig::*member;
  double min;
  double max;
  const char* description;
};

constexpr RealKey kKeys[] = {
    {"accel_time_constant_s", &OrientationFilterConfig::accel_time_constant_s, 0.05, 100.0,
     "tilt correction: time constant of the low-pass on the specific force (inertial frame)"},
    {"accel_trust_time_constant_s", &OrientationFilterConfig::accel_trust_time_constant_s, 0.0,
     10.0, "accel trust: time constant of the low-passed deviation of |a| from 1 g (0: none)"},
    {"accel_trust_attack_time_constant_s",
     &OrientationFilterConfig::accel_trust_attack_time_constant_s, 0.0, 10.0,
     "accel trust: time constant while the deviation rises (an envelope: fast attack)"},
    {"accel_trust_full_m_s2", &OrientationFilterConfig::accel_trust_full_m_s2, 0.0, 50.0,
     "accel trust: low-passed deviation from 1 g below this means full trust"},
    {"accel_trust_zero_m_s2", &OrientationFilterConfig::accel_trust_zero_m_s2, 0.01, 100.0,
     "accel trust: low-passed deviation at or above this means none (linear in between)"},
    {"init_time_s", &OrientationFilterConfig::init_time_s, 0.0, 10.0,
     "initialisation from gravity: the specific force is averaged over this long"},
    {"rest_filter_time_constant_s", &OrientationFilterConfig::rest_filter_time_constant_s, 0.01,
     10.0, "rest detector: time constant of its low-passes"},
    {"rest_gyro_threshold_rad_s", &OrientationFilterConfig::rest_gyro_threshold_rad_s, 0.0001, 1.0,
     "rest detector: RMS gyro deviation from its low-pass below this"},
    {"rest_accel_threshold_m_s2", &OrientationFilterConfig::rest_accel_threshold_m_s2, 0.001, 10.0,
     "rest detector: RMS accel deviation from its low-pass below this"},
    {"rest_gyro_bias_max_rad_s", &OrientationFilterConfig::rest_gyro_bias_max_rad_s, 0.0001, 1.0,
     "rest detector: low-passed gyro (the bias, if at rest) below this"},
    {"rest_min_time_s", &OrientationFilterConfig::rest_min_time_s, 0.05, 60.0,
     "rest detector: conditions held this long mean rest"},
    {"bias_time_constant_s", &OrientationFilterConfig::bias_time_constant_s, 0.05, 100.0,
     "at rest the gyro bias estimate follows the gyro with this time constant"},
    {"nominal_time_step_s", &OrientationFilterConfig::nominal_time_step_s, 1e-5, 0.1,
     "time step the coefficients are first computed for (others recompute them)"},
    {"max_time_step_s", &OrientationFilterConfig::max_time_step_s, 1e-4, 1.0,
     "a sample whose time step is outside (0, this] is ignored and flagged"},
    {"norm_error_limit", &OrientationFilterConfig::norm_error_limit, 1e-9, 0.5,
     "S24: quaternion norm error that flags the orientation invalid"},
    {"gravity_plausible_deviation_m_s2", &OrientationFilterConfig::gravity_plausible_deviation_m_s2,
     0.1, 9.0, "S24: low-passed specific force further than this from 1 g flags it invalid"},
    {"gyro_saturation_rad_s", &OrientationFilterConfig::gyro_saturation_rad_s, 0.0, 200.0,
     "a gyro axis at or above this is flagged saturated (0: not checked)"},
    {"accel_saturation_m_s2", &OrientationFilterConfig::accel_saturation_m_s2, 0.0, 2000.0,
     "an accel axis at or above this is saturated and not used for tilt (0: not checked)"},
};

constexpr std::uint32_t bit(OrientationFlag f) noexcept { return static_cast<std::uint32_t>(f); }

/// Below this |‖q‖² − 1| a quaternion is renormalised by the series instead of sqrt + division.
constexpr double kSeriesNormLimit = 1e-6;

/// The factor that scales q to unit norm, and ‖q‖ − 1 (the S24 norm error, signed). A product
/// of unit quaternions is unit up to rounding: for e = ‖q‖² − 1 below kSeriesNormLimit the series
/// 1/‖q‖ = 1 − e/2 + 3e²/8 and ‖q‖ − 1 = e/2 − e²/8 are exact to below rounding (the next terms
/// are < 0.32·|e|³ ≤ 3.2e-19) and need neither sqrt nor a division, both long-latency
/// instructions on the update's critical path. q = 0 gives factor 1 (it stays 0, norm error −1).
struct NormFactor {
  double factor;
  double norm_error;
};
inline NormFactor unit_factor(const Quat& q) noexcept {
  const double e = q.squaredNorm() - 1.0;
  if (std::abs(e) < kSeriesNormLimit) return {1.0 - e * (0.5 - 0.375 * e), e * (0.5 - 0.125 * e)};
  const double n = std::sqrt(e + 1.0);
  return {n > 0.0 ? 1.0 / n : 1.0, n - 1.0};
}


}  // namespace

void describe(schema::Section& section, OrientationFilterConfig& config) {
  const OrientationFilterConfig defaults{};
  for (const auto& k : kKeys) {
    section.real(k.key, config.*k.member, k.min, k.max, k.description, defaults.*k.member);
  }
  section.require_less("accel_trust_full_m_s2", "accel_trust_zero_m_s2");
}

void validate(const OrientationFilterConfig& config) {
  for (const auto& k : kKeys) {
    const double v = config.*k.member;
    if (!(v >= k.min && v <= k.max)) {
      throw std::invalid_argument("orientation." + std::string(k.key) + " = " + std::to_string(v) +
                                  " is outside [" + std::to_string(k.min) + ", " +
                                  std::to_string(k.max) + "]; set it within the range");
    }
  }
  if (!(config.accel_trust_full_m_s2 < config.accel_trust_zero_m_s2)) {
    throw std::invalid_argument(
        "orientation.accel_trust_full_m_s2 must be below orientation.accel_trust_zero_m_s2");
  }
}

OrientationFilter::OrientationFilter(const OrientationFilterConfig& config) : config_(config) {
  validate(config_);
  accel_trust_inverse_span_ = 1.0 / (config_.accel_trust_zero_m_s2 - config_.accel_trust_full_m_s2);
  rest_gyro_threshold_sq_ = config_.rest_gyro_threshold_rad_s * config_.rest_gyro_threshold_rad_s;
  rest_accel_threshold_sq_ = config_.rest_accel_threshold_m_s2 * config_.rest_accel_threshold_m_s2;
  rest_gyro_bias_max_sq_ = config_.rest_gyro_bias_max_rad_s * config_.rest_gyro_bias_max_rad_s;
  prepare_coefficients(config_.nominal_time_step_s);
}

OrientationFilter::Biquad OrientationFilter::butterworth_lowpass(double time_constant_s,
                                                                 double dt_s) noexcept {
  // Second-order Butterworth, cut-off f_c = 1/(2π τ), bilinear transform with prewarping:
  // K = tan(π f_c dt) = tan(dt / (2τ)).
  constexpr double kSqrt2 = 1.4142135623730951;
  // For x = dt/(2τ) < 0.05 (dt ≪ τ, always so in use) the series x + x³/3 + 2x⁵/15 is exact to
  // < 1e-10 relative and avoids a tan call when the time step changes every sample (jitter).
  const double x = 0.5 * dt_s / time_constant_s;
  const double x2 = x * x;
  const double k = x < 0.05 ? x * (1.0 + x2 * (1.0 / 3.0 + x2 * (2.0 / 15.0))) : std::tan(x);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + kSqrt2 * k + k2);
  Biquad c;
  c.b0 = k2 * norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k2 - 1.0) * norm;
  c.a2 = (1.0 - kSqrt2 * k + k2) * norm;
  return c;
}

void OrientationFilter::prepare_coefficients(double dt_s) noexcept {
  coefficient_dt_s_ = dt_s;
  accel_lowpass_ = butterworth_lowpass(config_.accel_time_constant_s, dt_s);
  // First-order low-passes: α = dt / (τ + dt), stable for every dt, ≈ 1 − e^(−dt/τ) for dt ≪ τ.
  rest_alpha_ = dt_s / (config_.rest_filter_time_constant_s + dt_s);
  trust_alpha_ = dt_s / (config_.accel_trust_time_constant_s + dt_s);
  trust_attack_alpha_ = dt_s / (config_.accel_trust_attack_time_constant_s + dt_s);
  bias_alpha_ = dt_s / (config_.bias_time_constant_s + dt_s);
}

// rt-safe
void OrientationFilter::update(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                               double dt_s) noexcept {
  OrientationFilterState& s = state_;
  std::uint32_t flags = s.initialised ? 0u : bit(OrientationFlag::kNotInitialised);
  // A NaN or ±Inf in any input makes the sum non-finite (cheaper than testing each value).
  if (!std::isfinite(gyro_rad_s.sum() + accel_m_s2.sum())) {
    s.flags = flags | bit(OrientationFlag::kInputNonFinite);
    ++s.ignored_samples;
    return;
  }
  const bool first = !s.initialised;
  if (!(dt_s > 0.0 && dt_s <= config_.max_time_step_s) && !first) {
    s.flags = flags | bit(OrientationFlag::kBadTimeStep);
    ++s.ignored_samples;
    return;
  }
  if (first)
    dt_s = std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= config_.max_time_step_s
               ? dt_s
               : config_.nominal_time_step_s;
  if (dt_s != coefficient_dt_s_) prepare_coefficients(dt_s);

  // Input checks: saturation, and the trust given to the specific force.
  if (config_.gyro_saturation_rad_s > 0.0 &&
      gyro_rad_s.cwiseAbs().maxCoeff() >= config_.gyro_saturation_rad_s) {
    flags |= bit(OrientationFlag::kGyroSaturated);
  }
  const double deviation_m_s2 = std::abs(accel_m_s2.norm() - kStandardGravity_m_s2);
  const double deviation_lowpass_m_s2 =
      first ? deviation_m_s2
            : s.accel_deviation_lowpass_m_s2 +
                  (deviation_m_s2 > s.accel_deviation_lowpass_m_s2 ? trust_attack_alpha_
                                                                   : trust_alpha_) *
                      (deviation_m_s2 - s.accel_deviation_lowpass_m_s2);
  double weight = 1.0;
  if (deviation_lowpass_m_s2 > config_.accel_trust_full_m_s2) {
    weight =
        deviation_lowpass_m_s2 >= config_.accel_trust_zero_m_s2
            ? 0.0
            : (config_.accel_trust_zero_m_s2 - deviation_lowpass_m_s2) * accel_trust_inverse_span_;
    flags |= bit(OrientationFlag::kAccelDistrusted);
  }
  if (config_.accel_saturation_m_s2 > 0.0 &&
      accel_m_s2.cwiseAbs().maxCoeff() >= config_.accel_saturation_m_s2) {
    flags |= bit(OrientationFlag::kAccelSaturated);
    weight = 0.0;
  }

  // 1. Rest detector on the raw signals; the bias follows the gyro while at rest.
  Vec3 rest_gyro = s.rest_gyro_lowpass_rad_s;
  Vec3 rest_accel = s.rest_accel_lowpass_m_s2;
  double gyro_dev_sq = s.rest_gyro_deviation_sq;
  double accel_dev_sq = s.rest_accel_deviation_sq;
  double rest_elapsed_s = s.rest_elapsed_s;
  Vec3 bias = s.gyro_bias_rad_s;
  if (first) {
    rest_gyro = gyro_rad_s;
    rest_accel = accel_m_s2;
    gyro_dev_sq = 0.0;
    accel_dev_sq = 0.0;
    rest_elapsed_s = 0.0;
  } else {
    rest_gyro += rest_alpha_ * (gyro_rad_s - rest_gyro);
    rest_accel += rest_alpha_ * (accel_m_s2 - rest_accel);
    gyro_dev_sq += rest_alpha_ * ((gyro_rad_s - rest_gyro).squaredNorm() - gyro_dev_sq);
    accel_dev_sq += rest_alpha_ * ((accel_m_s2 - rest_accel).squaredNorm() - accel_dev_sq);
    const bool still = (gyro_rad_s - rest_gyro).squaredNorm() < rest_gyro_threshold_sq_ &&
                       gyro_dev_sq < rest_gyro_threshold_sq_ &&
                       accel_dev_sq < rest_accel_threshold_sq_ &&
                       rest_gyro.squaredNorm() < rest_gyro_bias_max_sq_ &&
                       (flags & bit(OrientationFlag::kGyroSaturated)) == 0;
    rest_elapsed_s = still ? rest_elapsed_s + dt_s : 0.0;
  }
  const bool at_rest = rest_elapsed_s >= config_.rest_min_time_s;
  if (at_rest) bias += bias_alpha_ * (gyro_rad_s - bias);

  // 2. Strapdown integration of the bias-corrected rate: q ← q ⊗ exp(ω dt / 2).
  Quat sensor_to_inertial = s.sensor_to_inertial;
  if (!first) {
    const Vec3 rate_rad_s = gyro_rad_s - bias;
    // exp of half the rotation vector, h = |ω| dt / 2. Per sample h is small: below 0.05 rad
    // the Taylor series of sin(h)/h and cos(h) to h⁶ are exact to < 1e-13 and need no sqrt or
    // sincos call.
    const double h2 = 0.25 * dt_s * dt_s * rate_rad_s.squaredNorm();
    double sin_h_over_h;
    double cos_h;
    if (h2 < 0.0025) {
      // sin(h)/h = 1 − h²/6 + h⁴/120 − h⁶/5040, cos h = 1 − h²/2 + h⁴/24 − h⁶/720, evaluated as
      // (a + b·h²) + h⁴·(c + d·h²) (Estrin): the two halves run in parallel, so the chain from
      // the gyro to the quaternion is about half as long as the nested (Horner) form's.
      // (By the reciprocals: a division by a constant stays a division, ~15 cycles each.)
      const double h4 = h2 * h2;
      sin_h_over_h = (1.0 - h2 * (1.0 / 6.0)) + h4 * ((1.0 / 120.0) - h2 * (1.0 / 5040.0));
      cos_h = (1.0 - h2 * 0.5) + h4 * ((1.0 / 24.0) - h2 * (1.0 / 720.0));
    } else {
      const double h = std::sqrt(h2);
      sin_h_over_h = std::sin(h) / h;
      cos_h = std::cos(h);
    }
    const Vec3 v = (0.5 * dt_s * sin_h_over_h) * rate_rad_s;
    const Quat step(cos_h, v.x(), v.y(), v.z());
    sensor_to_inertial = sensor_to_inertial * step;
  }
  // One norm for the S24 check and the renormalisation.
  const NormFactor si_norm = unit_factor(sensor_to_inertial);
  const double norm_error = std::abs(si_norm.norm_error);
  if (norm_error > config_.norm_error_limit) flags |= bit(OrientationFlag::kNormError);
  // The specific force is rotated by the product before its renormalisation when the norm error
  // is in the series range (|‖q‖ − 1| < 5e-7, in practice ~1e-16: the state is renormalised
  // every sample), which changes it by at most that relative amount and takes the
  // renormalisation off the chain gyro → quaternion → specific force → tilt correction.
  const Quat integrated = sensor_to_inertial;
  sensor_to_inertial.coeffs() *= si_norm.factor;

  // 3. The specific force in the inertial frame, low-passed (initially: averaged).
  // (A branch, not a select: a predicted branch does not wait for the norm.)
  Vec3 accel_inertial;
  if (norm_error < 0.5 * kSeriesNormLimit) {
    accel_inertial = integrated * accel_m_s2;
  } else {
    accel_inertial = sensor_to_inertial * accel_m_s2;
  }
  Vec3 lowpass = s.accel_lowpass_in_inertial_m_s2;
  Vec3 memory1 = s.accel_filter_memory1;
  Vec3 memory2 = s.accel_filter_memory2;
  double init_elapsed_s = s.init_elapsed_s;
  std::uint64_t init_samples = s.init_samples;
  const Biquad& c = accel_lowpass_;
  if (first || init_elapsed_s < config_.init_time_s) {
    // Initialisation from gravity: a running mean of the (trusted) samples, the filter held in
    // steady state at it, so the tilt is right from the first sample and converges as 1/√N.
    if (first) {
      lowpass = accel_inertial;
      init_elapsed_s = 0.0;
      init_samples = weight > 0.0 ? 1 : 0;
    } else if (weight > 0.0) {
      ++init_samples;
      lowpass += (accel_inertial - lowpass) / static_cast<double>(init_samples);
    }
    init_elapsed_s += first ? 0.0 : dt_s;
    memory1 = (1.0 - c.b0) * lowpass;
    memory2 = (c.b2 - c.a2) * lowpass;
  } else if (weight > 0.0) {  // weight 0: the filter holds (a biquad fed its own output would not)
    const Vec3 input =
        weight == 1.0 ? accel_inertial : weight * accel_inertial + (1.0 - weight) * lowpass;
    const Vec3 output = c.b0 * input + memory1;
    memory1 = c.b1 * input - c.a1 * output + memory2;
    memory2 = c.b2 * input - c.a2 * output;
    lowpass = output;
  }

  // 4. Tilt correction: rotate the low-passed specific force, seen in the world, exactly onto
  // world +z (the smallest rotation, about a horizontal axis).
  Quat inertial_to_world = s.inertial_to_world;
  const double lowpass_norm = lowpass.norm();
  if (lowpass_norm > 1e-6) {
    // u = the low-pass seen in the world, |u| = L. The smallest rotation taking u onto +z is
    // (L + u_z, u × z) = (L + u_z, u_y, −u_x, 0) normalised; its norm² is 2L(L + u_z). Scaled
    // by 1/(2L) instead, its norm² is (L + u_z)/(2L) = 1 − θ²/4 + … for a correction of θ: the
    // product with q_IW is then unit to within the per-sample correction's θ²/4, and the one
    // unit_factor() below (series for a small θ, exact otherwise) makes it unit. This saves the
    // sqrt and the division of normalising the correction first.
    const Vec3 u = inertial_to_world * lowpass;
    const double cw = lowpass_norm + u.z();
    const Quat q = inertial_to_world;
    if (cw > 2e-12 * lowpass_norm) {  // the sqrt((1 + v_z)/2) > 1e-6 of the normalised form
      const double k = 0.5 / lowpass_norm;
      const double w = k * cw, x = k * u.y(), y = -k * u.x();  // its z is 0
      inertial_to_world =
          Quat(w * q.w() - x * q.x() - y * q.y(), w * q.x() + x * q.w() + y * q.z(),
               w * q.y() - x * q.z() + y * q.w(), w * q.z() + x * q.y() - y * q.x());
    } else {  // upside down: half turn about x, (0, 1, 0, 0) ⊗ q
      inertial_to_world = Quat(-q.x(), q.w(), -q.z(), q.y());
    }
  }
  // Also when not corrected: a restored state may hold a non-unit one. The output is the product
  // with the corrected quaternion scaled afterwards (the factor is found in parallel with the
  // product, not before it); both factors are then unit to rounding, so the product is.
  const double iw_factor = unit_factor(inertial_to_world).factor;
  const Quat corrected = inertial_to_world;
  inertial_to_world.coeffs() *= iw_factor;
  Quat sensor_to_world = corrected * sensor_to_inertial;
  sensor_to_world.coeffs() *= iw_factor;

  // One sum over everything that becomes state: a NaN or ±Inf anywhere makes it non-finite.
  // (Summed element-wise first: the quaternions' four lanes in two SSE additions each.)
  const double state_sum =
      (sensor_to_world.coeffs() + sensor_to_inertial.coeffs() + inertial_to_world.coeffs()).sum() +
      (bias + lowpass + memory1 + memory2 + rest_gyro + rest_accel).sum() + gyro_dev_sq +
      accel_dev_sq + deviation_lowpass_m_s2;
  const bool finite = std::isfinite(state_sum);
  if (!finite) {
    s.flags = flags | bit(OrientationFlag::kStateNonFinite);
    ++s.ignored_samples;
    return;
  }

  // Commit.
  const double gravity_m_s2 = lowpass_norm;
  // While the initial mean is still forming (a log may start walking: a partial stride's mean
  // specific force is not 1 g) the magnitude is not judged; the output says it is initialising.
  if (init_elapsed_s < config_.init_time_s) {
    flags |= bit(OrientationFlag::kInitialising);
  } else if (std::abs(gravity_m_s2 - kStandardGravity_m_s2) >
             config_.gravity_plausible_deviation_m_s2) {
    flags |= bit(OrientationFlag::kGravityImplausible);
  }
  flags &= ~bit(OrientationFlag::kNotInitialised);
  s.sensor_to_world = sensor_to_world;
  // Third row of R(q): R^T·z, world up in sensor axes.
  const double qw = sensor_to_world.w(), qx = sensor_to_world.x(), qy = sensor_to_world.y(),
               qz = sensor_to_world.z();
  s.up_in_sensor =
      Vec3(2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy));
  s.gyro_bias_rad_s = bias;
  s.at_rest = at_rest;
  s.initialised = true;
  s.flags = flags;
  s.accel_weight = weight;
  s.gravity_lowpass_m_s2 = gravity_m_s2;
  s.norm_error = norm_error;
  ++s.accepted_samples;
  s.sensor_to_inertial = sensor_to_inertial;
  s.inertial_to_world = inertial_to_world;
  s.accel_lowpass_in_inertial_m_s2 = lowpass;
  s.accel_filter_memory1 = memory1;
  s.accel_filter_memory2 = memory2;
  s.init_elapsed_s = init_elapsed_s;
  s.init_samples = init_samples;
  s.rest_gyro_lowpass_rad_s = rest_gyro;
  s.rest_accel_lowpass_m_s2 = rest_accel;
  s.rest_gyro_deviation_sq = gyro_dev_sq;
  s.rest_accel_deviation_sq = accel_dev_sq;
  s.rest_elapsed_s = rest_elapsed_s;
  s.accel_deviation_lowpass_m_s2 = deviation_lowpass_m_s2;
}

}  // namespace hesa::estimation

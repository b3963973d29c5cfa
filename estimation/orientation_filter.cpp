#include "estimation/orientation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/units.hpp"
#include "estimation/quat_pair.hpp"

namespace hesa::estimation {

namespace {

using namespace pair;  // V3, Q4 and their operations

constexpr std::uint32_t bit(OrientationFlag f) noexcept { return static_cast<std::uint32_t>(f); }

}  // namespace

OrientationFilter::OrientationFilter(const OrientationFilterConfig& config) : config_(config) {
  validate(config_);
  accel_trust_inverse_span_ = 1.0 / (config_.accel_trust_zero_m_s2 - config_.accel_trust_full_m_s2);
  rest_gyro_threshold_sq_ = config_.rest_gyro_threshold_rad_s * config_.rest_gyro_threshold_rad_s;
  rest_accel_threshold_sq_ = config_.rest_accel_threshold_m_s2 * config_.rest_accel_threshold_m_s2;
  motion_bias_gain_ =
      config_.motion_bias_time_constant_s > 0.0 ? 1.0 / config_.motion_bias_time_constant_s : 0.0;
  prepare_coefficients(config_.nominal_time_step_s);
}

void OrientationFilter::prepare_coefficients(double dt_s) noexcept {
  // With host-timed stamps this runs on every sample. Its six divisions are done two at a time
  // (a pair division is the same IEEE division in each lane, so the values are those of six
  // scalar divisions): the divider is not pipelined, and a pair costs about what one scalar does.
  coefficient_dt_s_ = dt_s;
  // Second-order Butterworth for the specific force, cut-off f_c = 1/(2π τ), bilinear
  // transform with prewarping: K = tan(π f_c dt) = tan(dt / (2τ)).
  // First-order low-passes: α = dt / (τ + dt), stable for every dt, ≈ 1 − e^(−dt/τ) for dt ≪ τ.
  const DoublePair x_rest =
      DoublePair{dt_s, dt_s} /
      DoublePair{2.0 * config_.accel_time_constant_s, config_.rest_filter_time_constant_s + dt_s};
  const DoublePair trust =
      DoublePair{dt_s, dt_s} / DoublePair{config_.accel_trust_time_constant_s + dt_s,
                                          config_.accel_trust_attack_time_constant_s + dt_s};
  rest_alpha_ = x_rest[1];
  trust_alpha_ = trust[0];
  trust_attack_alpha_ = trust[1];
  constexpr double kSqrt2 = 1.4142135623730951;
  // For x = dt/(2τ) < 0.05 (dt ≪ τ, always so in use) the series x + x³/3 + 2x⁵/15 is exact to
  // < 1e-10 relative and avoids a tan call when the time step changes every sample (jitter).
  const double x = x_rest[0];
  const double x2 = x * x;
  const double k = x < 0.05 ? x * (1.0 + x2 * (1.0 / 3.0 + x2 * (2.0 / 15.0))) : std::tan(x);
  const double k2 = k * k;
  const DoublePair norm_bias =
      DoublePair{1.0, dt_s} /
      DoublePair{1.0 + kSqrt2 * k + k2, config_.bias_time_constant_s + dt_s};
  const double norm = norm_bias[0];
  bias_alpha_ = norm_bias[1];
  Biquad& c = accel_lowpass_;
  c.b0 = k2 * norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k2 - 1.0) * norm;
  c.a2 = (1.0 - kSqrt2 * k + k2) * norm;
}

// rt-safe
void OrientationFilter::update(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                               double dt_s) noexcept {
  // The steady case (initialised, initial averaging over, finite inputs, a valid time step) is
  // step<true>: the same code with those branches folded away; everything else is step<false>.
  // A NaN or ±Inf in any input makes the sum non-finite (cheaper than testing each value).
  if (std::isfinite(gyro_rad_s.sum() + accel_m_s2.sum()) && dt_s > 0.0 &&
      dt_s <= config_.max_time_step_s && state_.initialised &&
      !(state_.init_elapsed_s < config_.init_time_s)) [[likely]] {
    step<true>(gyro_rad_s, accel_m_s2, dt_s);
  } else {
    step_general(gyro_rad_s, accel_m_s2, dt_s);
  }
}

void OrientationFilter::step_general(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                                     double dt_s) noexcept {
  step<false>(gyro_rad_s, accel_m_s2, dt_s);
}

template <bool kSteady>
inline void OrientationFilter::step(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                                    double dt_s) noexcept {
  OrientationFilterState& s = state_;
  std::uint32_t flags = kSteady || s.initialised ? 0u : bit(OrientationFlag::kNotInitialised);
  // A NaN or ±Inf in any input makes the sum non-finite (cheaper than testing each value).
  if (!kSteady && !std::isfinite(gyro_rad_s.sum() + accel_m_s2.sum())) {
    s.flags = flags | bit(OrientationFlag::kInputNonFinite);
    ++s.ignored_samples;
    return;
  }
  const bool first = !kSteady && !s.initialised;
  if (!kSteady && !(dt_s > 0.0 && dt_s <= config_.max_time_step_s) && !first) {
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
  const V3 gyro = load(gyro_rad_s);
  const V3 accel = load(accel_m_s2);
  const double deviation_m_s2 = std::abs(std::sqrt(squared_norm(accel)) - kStandardGravity_m_s2);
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
  V3 rest_gyro = load(s.rest_gyro_lowpass_rad_s);
  V3 rest_accel = load(s.rest_accel_lowpass_m_s2);
  double gyro_dev_sq = s.rest_gyro_deviation_sq;
  double accel_dev_sq = s.rest_accel_deviation_sq;
  double rest_elapsed_s = s.rest_elapsed_s;
  V3 bias = load(s.gyro_bias_rad_s);
  if (first) {
    rest_gyro = gyro;
    rest_accel = accel;
    gyro_dev_sq = 0.0;
    accel_dev_sq = 0.0;
    rest_elapsed_s = 0.0;
  } else {
    rest_gyro = rest_gyro + rest_alpha_ * (gyro - rest_gyro);
    rest_accel = rest_accel + rest_alpha_ * (accel - rest_accel);
    const double gyro_sq = squared_norm(gyro - rest_gyro);
    gyro_dev_sq += rest_alpha_ * (gyro_sq - gyro_dev_sq);
    accel_dev_sq += rest_alpha_ * (squared_norm(accel - rest_accel) - accel_dev_sq);
    const bool still = gyro_sq < rest_gyro_threshold_sq_ && gyro_dev_sq < rest_gyro_threshold_sq_ &&
                       accel_dev_sq < rest_accel_threshold_sq_ &&
                       std::max({std::abs(rest_gyro.xy[0]), std::abs(rest_gyro.xy[1]),
                                 std::abs(rest_gyro.z)}) < config_.rest_gyro_bias_max_rad_s &&
                       (flags & bit(OrientationFlag::kGyroSaturated)) == 0;
    rest_elapsed_s = still ? rest_elapsed_s + dt_s : 0.0;
  }
  const bool at_rest = rest_elapsed_s >= config_.rest_min_time_s;
  V3 rest_bias = load(s.rest_gyro_bias_rad_s);
  if (at_rest) {
    bias = bias + bias_alpha_ * (gyro - bias);
    rest_bias = bias;
  }

  // 2. Strapdown integration of the bias-corrected rate: q ← q ⊗ exp(ω dt / 2).
  Q4 sensor_to_inertial = load(s.sensor_to_inertial);
  if (!first) {
    const V3 rate_rad_s = gyro - bias;
    // exp of half the rotation vector, h = |ω| dt / 2. Per sample h is small: below 0.05 rad
    // the Taylor series of sin(h)/h and cos(h) to h⁶ are exact to < 1e-13 and need no sqrt or
    // sincos call.
    const double h2 = 0.25 * dt_s * dt_s * squared_norm(rate_rad_s);
    double sin_h_over_h;
    double cos_h;
    if (h2 < 0.0025) [[likely]] {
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
    const V3 v = (0.5 * dt_s * sin_h_over_h) * rate_rad_s;
    sensor_to_inertial = product(sensor_to_inertial, Q4{v.xy, DoublePair{v.z, cos_h}});
  }
  // One norm for the S24 check and the renormalisation.
  const NormFactor si_norm = unit_factor(sensor_to_inertial);
  const double norm_error = std::abs(si_norm.norm_error);
  if (norm_error > config_.norm_error_limit) flags |= bit(OrientationFlag::kNormError);
  // The specific force is rotated by the product before its renormalisation when the norm error
  // is in the series range (|‖q‖ − 1| < 5e-7, in practice ~1e-16: the state is renormalised
  // every sample), which changes it by at most that relative amount and takes the
  // renormalisation off the chain gyro → quaternion → specific force → tilt correction.
  const Q4 integrated = sensor_to_inertial;
  sensor_to_inertial = sensor_to_inertial * si_norm.factor;

  // 3. The specific force in the inertial frame, low-passed (initially: averaged).
  // (A branch, not a select: a predicted branch does not wait for the norm.)
  V3 accel_inertial;
  if (norm_error < 0.5 * kSeriesNormLimit) [[likely]] {
    accel_inertial = rotate(integrated, accel);
  } else {
    accel_inertial = rotate(sensor_to_inertial, accel);
  }
  V3 lowpass = load(s.accel_lowpass_in_inertial_m_s2);
  V3 memory1 = load(s.accel_filter_memory1);
  V3 memory2 = load(s.accel_filter_memory2);
  double init_elapsed_s = s.init_elapsed_s;
  std::uint64_t init_samples = s.init_samples;
  const Biquad& c = accel_lowpass_;
  const bool averaging = !kSteady && (first || init_elapsed_s < config_.init_time_s);
  if (averaging) {
    // Initialisation from gravity: a running mean of the (trusted) samples, the filter held in
    // steady state at it, so the tilt is right from the first sample and converges as 1/√N.
    if (first) {
      lowpass = accel_inertial;
      init_elapsed_s = 0.0;
      init_samples = weight > 0.0 ? 1 : 0;
    } else if (weight > 0.0) {
      ++init_samples;
      const double n = static_cast<double>(init_samples);
      const V3 d = accel_inertial - lowpass;
      lowpass = lowpass + V3{d.xy / n, d.z / n};
    }
    init_elapsed_s += first ? 0.0 : dt_s;
    memory1 = V3{DoublePair{0.0, 0.0}, 0.0};  // steady state: no increment pending
    memory2 = memory1;
  } else if (weight > 0.0) [[likely]] {  // weight 0: the filter holds (a biquad fed its own
                                         // output would not)
    const V3 input =
        weight == 1.0 ? accel_inertial : weight * accel_inertial + (1.0 - weight) * lowpass;
    // The Butterworth in increment form (docs/orientation-filter.md, step 4).
    const V3 increment = c.b0 * (input - lowpass) + memory1;
    lowpass = lowpass + increment;
    const V3 error = input - lowpass;
    memory1 = (c.b1 * error - (c.b2 - c.a2) * increment) + memory2;
    memory2 = c.b2 * error;
  }

  // 4. Tilt correction: rotate the low-passed specific force, seen in the world, exactly onto
  // world +z (the smallest rotation, about a horizontal axis).
  Q4 inertial_to_world = load(s.inertial_to_world);
  const double lowpass_norm = std::sqrt(squared_norm(lowpass));
  // The correction's axis times the sine of its angle, (u_y, −u_x, 0)/L, world axes.
  DoublePair correction_world{0.0, 0.0};
  if (lowpass_norm > 1e-6) [[likely]] {
    // u = the low-pass seen in the world, |u| = L. The smallest rotation taking u onto +z is
    // (L + u_z, u × z) = (L + u_z, u_y, −u_x, 0) normalised; its norm² is 2L(L + u_z). Scaled
    // by 1/(2L) instead, its norm² is (L + u_z)/(2L) = 1 − θ²/4 + … for a correction of θ: the
    // product with q_IW is then unit to within the per-sample correction's θ²/4, and the one
    // unit_factor() below (series for a small θ, exact otherwise) makes it unit. This saves the
    // sqrt and the division of normalising the correction first.
    const V3 u = rotate(inertial_to_world, lowpass);
    const double cw = lowpass_norm + u.z;
    const Q4 q = inertial_to_world;
    if (cw > 2e-12 * lowpass_norm) [[likely]] {  // the sqrt((1 + v_z)/2) > 1e-6 of the
                                                 // normalised form
      const double k = 0.5 / lowpass_norm;
      const double w = k * cw, x = k * u.xy[1], y = -k * u.xy[0];  // its z is 0
      correction_world = DoublePair{x, y} * 2.0;
      // (w, x, y, 0) ⊗ q: x = (w q_x + x q_w) + y q_z, y = (w q_y − x q_z) + y q_w,
      // z = (w q_z + x q_y) − y q_x, w = (w q_w − x q_x) − y q_y, two lanes at a time.
      inertial_to_world = {(w * q.xy + x * negate_lane1(swapped(q.zw))) + y * q.zw,
                           (w * q.zw + x * negate_lane1(swapped(q.xy))) - y * q.xy};
    } else {  // upside down: half turn about x, (0, 1, 0, 0) ⊗ q = (−q_x, q_w, −q_z, q_y)
      inertial_to_world = {negate_lane1(swapped(q.zw)), negate_lane1(swapped(q.xy))};
    }
  }
  // Also when not corrected: a restored state may hold a non-unit one. The output is the product
  // with the corrected quaternion scaled afterwards (the factor is found in parallel with the
  // product, not before it); both factors are then unit to rounding, so the product is.
  const double iw_factor = unit_factor(inertial_to_world).factor;
  const Q4 corrected = inertial_to_world;
  inertial_to_world = inertial_to_world * iw_factor;
  const Q4 sensor_to_world = product(corrected, sensor_to_inertial) * iw_factor;

  // 5. Gyro bias in motion: the tilt correction in sensor axes is the horizontal part of the bias
  // error per sample; the bias integrates it, within the limit around the last rest estimate.
  // This sample adds the increment found at the previous one (so the rotation below is not on
  // the chain from one sample's quaternion to the next one's integration).
  V3 bias_step{DoublePair{0.0, 0.0}, 0.0};
  if (!at_rest && !averaging && motion_bias_gain_ > 0.0) {
    const V3 moved = (bias + load(s.motion_bias_step_rad_s)) - rest_bias;
    const double limit = config_.motion_bias_limit_rad_s;
    bias = rest_bias +
           V3{min_pair(max_pair(moved.xy, DoublePair{-limit, -limit}), DoublePair{limit, limit}),
              std::min(std::max(moved.z, -limit), limit)};
    bias_step = -motion_bias_gain_ * rotate(conjugate(sensor_to_world), V3{correction_world, 0.0});
  }

  // One sum over everything that becomes state: a NaN or ±Inf anywhere makes it non-finite.
  // (Summed element-wise first: the quaternions' four lanes in two pair additions each.)
  const DoublePair q_xy = (sensor_to_world.xy + sensor_to_inertial.xy) + inertial_to_world.xy;
  const DoublePair q_zw = (sensor_to_world.zw + sensor_to_inertial.zw) + inertial_to_world.zw;
  // In the steady case the rest low-passes and the bias need no term of their own: a non-finite
  // ω̄ or ā makes |ω − ω̄|² or |a − ā|², so its low-pass, non-finite (α > 0), and a non-finite
  // bias makes the rate, so q_SI, non-finite. (Not so on the first sample: no integration.)
  const V3 v_sum =
      kSteady ? (((bias + bias_step) + lowpass) + memory1) + memory2
              : (((((bias + bias_step) + lowpass) + memory1) + memory2) + rest_gyro) + rest_accel;
  const double state_sum = lane_sum(q_xy + q_zw) + ((v_sum.xy[0] + v_sum.xy[1]) + v_sum.z) +
                           gyro_dev_sq + accel_dev_sq + deviation_lowpass_m_s2;
  if (!std::isfinite(state_sum)) [[unlikely]] {
    s.flags = flags | bit(OrientationFlag::kStateNonFinite);
    ++s.ignored_samples;
    return;
  }

  // Commit.
  const double gravity_m_s2 = lowpass_norm;
  // While the initial mean is still forming (a log may start walking: a partial stride's mean
  // specific force is not 1 g) the magnitude is not judged; the output says it is initialising.
  if (!kSteady && init_elapsed_s < config_.init_time_s) {
    flags |= bit(OrientationFlag::kInitialising);
  } else if (std::abs(gravity_m_s2 - kStandardGravity_m_s2) >
             config_.gravity_plausible_deviation_m_s2) {
    flags |= bit(OrientationFlag::kGravityImplausible);
  }
  flags &= ~bit(OrientationFlag::kNotInitialised);
  store(s.sensor_to_world, sensor_to_world);
  store(s.gyro_bias_rad_s, bias);
  store(s.motion_bias_step_rad_s, bias_step);
  if (!kSteady || at_rest) store(s.rest_gyro_bias_rad_s, rest_bias);  // changes only at rest
  s.at_rest = at_rest;
  if (!kSteady) s.initialised = true;
  s.flags = flags;
  s.accel_weight = weight;
  s.gravity_lowpass_m_s2 = gravity_m_s2;
  s.norm_error = norm_error;
  ++s.accepted_samples;
  store(s.sensor_to_inertial, sensor_to_inertial);
  store(s.inertial_to_world, inertial_to_world);
  store(s.accel_lowpass_in_inertial_m_s2, lowpass);
  store(s.accel_filter_memory1, memory1);
  store(s.accel_filter_memory2, memory2);
  if (!kSteady) {
    s.init_elapsed_s = init_elapsed_s;
    s.init_samples = init_samples;
  }
  store(s.rest_gyro_lowpass_rad_s, rest_gyro);
  store(s.rest_accel_lowpass_m_s2, rest_accel);
  s.rest_gyro_deviation_sq = gyro_dev_sq;
  s.rest_accel_deviation_sq = accel_dev_sq;
  s.rest_elapsed_s = rest_elapsed_s;
  s.accel_deviation_lowpass_m_s2 = deviation_lowpass_m_s2;
}

}  // namespace hesa::estimation

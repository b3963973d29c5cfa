#include "safety/limiter.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hesa::safety {

namespace {

constexpr std::size_t bit_index(Limit l) noexcept {
  return static_cast<std::size_t>(std::countr_zero(static_cast<std::uint32_t>(l)));
}

void flag(LimiterResult& r, Limit l, double value, double threshold) noexcept {
  r.limits.set(l);
  r.value[bit_index(l)] = value;
  r.threshold[bit_index(l)] = threshold;
}

}  // namespace

Limiter::Limiter(const SafetyConfig& c, double period_s) noexcept
    : torque_max_nm_(c.torque_max_nm),
      over_torque_nm_(c.measured_torque_factor * c.torque_max_nm),
      over_torque_ticks_(c.measured_torque_ticks),
      max_step_nm_(c.torque_rate_max_nm_s * period_s),
      rate_max_nm_s_(c.torque_rate_max_nm_s),
      flexion_limit_rad_(deg_to_rad(c.flexion_soft_limit_deg)),
      extension_limit_rad_(deg_to_rad(c.extension_soft_limit_deg)),
      margin_rad_(deg_to_rad(c.range_of_motion_margin_deg)),
      speed_limit_rad_s_(deg_to_rad(c.hip_speed_limit_deg_s)),
      derate_start_c_(c.drive_temperature_derate_start_c),
      temperature_limit_c_(c.drive_temperature_limit_c) {}

// rt-safe
void Limiter::check(const LimiterInput& in, LimiterState& st, LimiterChecks& c) const noexcept {
  c = LimiterChecks{};
  // S3: a non-finite desired torque, or non-finite motion figures the limits depend on.
  if (!std::isfinite(in.desired_nm)) {
    c.non_finite = true;
    c.non_finite_value = in.desired_nm;
  } else if (in.leg.angles_valid && (!std::isfinite(in.leg.hip_flexion_rad) ||
                                     !std::isfinite(in.leg.hip_flexion_velocity_rad_s))) {
    c.non_finite = true;
    c.non_finite_value = std::isfinite(in.leg.hip_flexion_rad) ? in.leg.hip_flexion_velocity_rad_s
                                                               : in.leg.hip_flexion_rad;
  }
  // S7: overshoot by more than the margin (the supervisor decides whether it latches).
  if (in.leg.angles_valid && std::isfinite(in.leg.hip_flexion_rad)) {
    if (in.leg.hip_flexion_rad > flexion_limit_rad_ + margin_rad_) {
      c.range_of_motion = true;
      c.range_of_motion_rad = in.leg.hip_flexion_rad;
      c.range_of_motion_limit_rad = flexion_limit_rad_ + margin_rad_;
    } else if (in.leg.hip_flexion_rad < -(extension_limit_rad_ + margin_rad_)) {
      c.range_of_motion = true;
      c.range_of_motion_rad = in.leg.hip_flexion_rad;
      c.range_of_motion_limit_rad = -(extension_limit_rad_ + margin_rad_);
    }
  }
  if (in.drive.present) {
    // S9 hard limit; a non-finite temperature is treated as too hot.
    if (!(in.drive.temperature_c < temperature_limit_c_)) {
      c.over_temperature = true;
      c.temperature_c = in.drive.temperature_c;
    }
    // S2: the latest measured torque, counted per tick; non-finite counts as above.
    if (!(std::fabs(in.drive.torque_nm) <= over_torque_nm_)) {
      ++st.over_torque_ticks;
    } else {
      st.over_torque_ticks = 0;
    }
    c.measured_torque_nm = in.drive.torque_nm;
    c.over_torque = st.over_torque_ticks >= over_torque_ticks_;
  } else {
    st.over_torque_ticks = 0;
  }
}

// rt-safe
void Limiter::shape(const LimiterInput& in, const LimiterSettings& s, LimiterState& st,
                    LimiterResult& r) const noexcept {
  r = LimiterResult{};
  const double previous = st.previous_command_nm;
  if (s.zero || !std::isfinite(in.desired_nm)) {
    r.command_nm = 0.0;
    st.previous_command_nm = 0.0;
    return;
  }
  const double bound = std::min(std::max(s.magnitude_max_nm, 0.0), torque_max_nm_);
  // The envelope the output must stay in: same sign as, and no larger than, the desired torque.
  const double desired = std::clamp(in.desired_nm, -bound, bound);
  double target = desired;
  bool removed = false;  // S6/S8 removal: immediate

  // S6: beyond a soft limit, no torque that moves the hip further out.
  if (in.leg.angles_valid) {
    if (in.leg.hip_flexion_rad > flexion_limit_rad_ && target > 0.0) {
      flag(r, Limit::kRangeOfMotion, in.leg.hip_flexion_rad, flexion_limit_rad_);
      target = 0.0;
      removed = true;
    } else if (in.leg.hip_flexion_rad < -extension_limit_rad_ && target < 0.0) {
      flag(r, Limit::kRangeOfMotion, in.leg.hip_flexion_rad, -extension_limit_rad_);
      target = 0.0;
      removed = true;
    }
    // S8: above the speed limit, no torque in the direction of motion.
    const double w = in.leg.hip_flexion_velocity_rad_s;
    if (std::fabs(w) > speed_limit_rad_s_ && target * w > 0.0) {
      flag(r, Limit::kSpeed, w, w > 0.0 ? speed_limit_rad_s_ : -speed_limit_rad_s_);
      target = 0.0;
      removed = true;
    }
  }
  // S9: linear derate across the soft band (check() latches at the hard limit).
  if (in.drive.present && in.drive.temperature_c > derate_start_c_) {
    const double factor = std::clamp(
        (temperature_limit_c_ - in.drive.temperature_c) / (temperature_limit_c_ - derate_start_c_),
        0.0, 1.0);
    if (target != 0.0) flag(r, Limit::kTemperatureDerate, in.drive.temperature_c, derate_start_c_);
    target *= factor;
  }
  // S1: magnitude.
  if (std::fabs(in.desired_nm) > bound) {
    flag(r, Limit::kTorqueMagnitude, in.desired_nm, bound);
  }
  // S5/S18/S26: the supervisor's scale.
  const double scale = std::clamp(s.scale, 0.0, 1.0);
  target *= scale;

  double out = target;
  if (!removed) {
    // S4: toward the target at most max_step per tick.
    out = std::clamp(target, previous - max_step_nm_, previous + max_step_nm_);
    if (out != target) {
      flag(r, Limit::kTorqueRate, (target - previous) * (rate_max_nm_s_ / max_step_nm_),
           rate_max_nm_s_);
    }
  }
  // Never more than, nor opposite to, the desired torque.
  out = std::clamp(out, std::min(0.0, desired), std::max(0.0, desired));
  if (!std::isfinite(out)) out = 0.0;  // unreachable: every term above is finite
  r.command_nm = out;
  st.previous_command_nm = out;
}

}  // namespace hesa::safety

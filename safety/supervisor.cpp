#include "safety/supervisor.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "common/units.hpp"

namespace hesa::safety {

namespace {

constexpr std::uint64_t mode_code(Mode from, Mode to) noexcept {
  return (static_cast<std::uint64_t>(from) << 8) | static_cast<std::uint64_t>(to);
}

}  // namespace

struct Supervisor::Tick {
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  SupervisorOutput* out = nullptr;
  FaultSet conditions;

  void emit(EventKind kind, std::uint64_t code, int side, int device, double value,
            double threshold) noexcept {
    if (out->event_count >= kMaxSupervisorEvents) return;  // bounded by construction
    Event& e = out->events[out->event_count++];
    e.tick = tick;
    e.stamp_ns = stamp_ns;
    e.kind = kind;
    e.code = code;
    e.side = static_cast<std::int8_t>(side);
    e.device = static_cast<std::int8_t>(device);
    e.value = value;
    e.threshold = threshold;
  }
};

Supervisor::Supervisor(const SafetyConfig& config, double period_s)
    : config_(config),
      period_s_(period_s),
      config_problem_(validate(config)),
      monitor_(config, period_s),
      limiter_(config, period_s),
      window_(period_s, 1.0),
      stream_timeout_ns_(s_to_ns(config.stream_timeout_s)),
      ticks_per_s_(1.0 / period_s),
      trunk_rate_limit_rad_s_(deg_to_rad(config.trunk_rate_limit_deg_s)),
      trunk_tilt_limit_rad_(deg_to_rad(config.trunk_tilt_limit_deg)) {
  if (config_problem_.empty() &&
      !(std::isfinite(period_s) && period_s > 0.0 && period_s < config.stream_timeout_s)) {
    config_problem_ = "control period T = " + std::to_string(period_s) +
                      " s must be finite, > 0 and below safety.stream_timeout_s = " +
                      std::to_string(config.stream_timeout_s) + " s";
  }
}

// rt-safe
void Supervisor::notify_parameter_change() noexcept { state_.ramp.fill(0.0); }

// rt-safe
void Supervisor::transition(Tick& t, Mode to, double value) noexcept {
  SupervisorState& st = state_;
  if (!is_legal_transition(st.mode, to)) {
    refuse(t, to, value);
    return;
  }
  t.emit(EventKind::kModeChange, mode_code(st.mode, to), -1, -1, value, 0.0);
  if (st.mode == Mode::kAssist || to == Mode::kFault) st.assist_armed = false;
  if (to == Mode::kAssist) {
    st.ramp.fill(0.0);
    st.link_factor = 1.0;
    st.stopping = false;
    st.link_ramp_down = false;
  }
  if (to == Mode::kCalibrating) st.calibration_restarted = false;
  if (to == Mode::kFault || to == Mode::kStandby) {
    st.ramp.fill(0.0);
    st.stopping = false;
    st.link_ramp_down = false;
    st.link_factor = 1.0;
  }
  st.mode = to;
}

// rt-safe
void Supervisor::refuse(Tick& t, Mode to, double value) noexcept {
  if (to == Mode::kAssist) state_.assist_armed = false;  // a refused request needs a new press
  t.emit(EventKind::kRefused, mode_code(state_.mode, to), -1, -1, value, 0.0);
}

// rt-safe
void Supervisor::step(const TickInput& raw, const SupervisorInput& in,
                      SupervisorOutput& out) noexcept {
  SupervisorState& st = state_;
  const Mode mode_at_start = st.mode;
  out.event_count = 0;
  out.limits = LimitSet{};
  out.side_limits = {};
  Tick t;
  t.tick = in.tick;
  t.stamp_ns = raw.stamp_ns;
  t.out = &out;

  // Raises a fault condition; latches it (and logs it, S31) unless it is already latched.
  auto raise = [&](Fault f, int side, int device, double value, double threshold,
                   bool latch = true) {
    t.conditions.set(f);
    if (latch && !st.latched.test(f)) {
      st.latched.set(f);
      t.emit(EventKind::kFault, static_cast<std::uint64_t>(f), side, device, value, threshold);
    }
  };
  LimitSet global;

  // S34 as seen here: the config (and T) the supervisor was built with.
  if (!config_problem_.empty()) raise(Fault::kConfigInvalid, -1, -1, 0.0, 0.0);

  // S16: emergency stop, from any mode, zero in this tick.
  if (raw.op.emergency_stop) raise(Fault::kEmergencyStop, -1, -1, 1.0, 0.0);

  // S12, S19–S24: every present IMU.
  bool imus_fresh = true;
  bool imus_consistent = true;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const DeviceHealth& h = in.devices[d];
    if (!h.present) {
      st.previous_disagreement_warning[d] = false;
      continue;
    }
    DeviceVerdict v;
    monitor_.update(raw.devices[d], h, raw.stamp_ns, st.mode != Mode::kBoot, st.devices[d], v);
    const int dev = static_cast<int>(d);
    imus_fresh = imus_fresh && v.fresh;
    if (v.stale) raise(Fault::kImuStale, -1, dev, v.age_s, config_.stream_timeout_s);
    if (v.stuck) {
      raise(Fault::kImuStale, -1, dev, static_cast<double>(st.devices[d].stuck_run),
            static_cast<double>(config_.stuck_samples_limit));
    }
    if (v.non_finite) raise(Fault::kImuStale, -1, dev, NAN, 0.0);
    if (v.bad_timestamp) {
      raise(Fault::kBadTimestamp, -1, dev, v.bad_timestamp_step_s, config_.timestamp_jump_limit_s);
    }
    if (v.sample_loss) {
      raise(Fault::kSampleLoss, -1, dev, static_cast<double>(v.largest_gap),
            static_cast<double>(config_.lost_samples_burst_limit));
    }
    if (v.saturated) {
      raise(Fault::kImuSaturated, -1, dev, v.saturation_share, config_.saturation_share_limit);
    }
    const bool accel_disagrees =
        !(v.disagreement_accel_m_s2 <= config_.chip_disagreement_accel_m_s2);
    if (v.disagreement) {
      raise(Fault::kChipDisagreement, -1, dev,
            accel_disagrees ? v.disagreement_accel_m_s2 : v.disagreement_gyro_rad_s,
            accel_disagrees ? config_.chip_disagreement_accel_m_s2
                            : deg_to_rad(config_.chip_disagreement_gyro_deg_s));
    }
    if (v.disagreement_warning) {
      global.set(Limit::kChipDisagreementWarning);
      if (!st.previous_disagreement_warning[d]) {
        t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kChipDisagreementWarning), -1,
               dev, accel_disagrees ? v.disagreement_accel_m_s2 : v.disagreement_gyro_rad_s,
               accel_disagrees ? config_.chip_disagreement_accel_m_s2
                               : deg_to_rad(config_.chip_disagreement_gyro_deg_s));
      }
    }
    st.previous_disagreement_warning[d] = v.disagreement_warning;
    if (v.orientation_invalid) {
      raise(Fault::kOrientationInvalid, -1, dev, v.quaternion_norm_error,
            config_.quaternion_norm_error_limit);
    }
    imus_consistent = imus_consistent && h.orientation_initialised && !v.orientation_invalid &&
                      !v.disagreement_warning && !v.saturated && !v.stuck && !v.non_finite;
  }

  // S12 (drives), S30, S29, S28.
  bool drives_fresh = true;
  bool drives_enabled_fb = true;
  bool drives_no_fault = true;
  bool any_drive = false;
  std::uint64_t rejected = 0;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const ActuatorFeedback& fb = raw.actuators[s];
    if (!fb.present) continue;
    any_drive = true;
    const int side = static_cast<int>(s);
    if (fb.fresh) {
      st.actuator_seen[s] = true;
      st.actuator_last_fresh_ns[s] = fb.stamp_ns;
    }
    const std::int64_t age_ns = raw.stamp_ns - st.actuator_last_fresh_ns[s];
    const bool fresh = st.actuator_seen[s] && age_ns <= stream_timeout_ns_;
    drives_fresh = drives_fresh && fresh;
    if (st.actuator_seen[s] && !fresh) {
      raise(Fault::kActuatorFeedbackStale, side, -1, ns_to_s(age_ns), config_.stream_timeout_s);
    }
    if (fb.drive_fault) {
      raise(Fault::kDriveFault, side, -1, static_cast<double>(fb.error_code), 0.0);
      drives_no_fault = false;
    }
    drives_enabled_fb = drives_enabled_fb && fb.enabled;
    rejected += fb.rejected_frames;
  }
  st.rejected_frames_total += rejected;
  window_.add(rejected, 0, st.rejected_frames);
  {
    const auto in_window = WindowCounter::numerator_sum(st.rejected_frames);
    if (in_window > static_cast<std::uint64_t>(config_.rejected_frames_limit_per_s)) {
      raise(Fault::kCanFrameRejected, -1, -1, static_cast<double>(in_window),
            static_cast<double>(config_.rejected_frames_limit_per_s));
    }
  }
  if (raw.bus == BusState::kBusOff || raw.bus == BusState::kRestarted) {
    raise(Fault::kCanBusOff, -1, -1, static_cast<double>(raw.bus), 0.0);
    drives_no_fault = false;
  } else if (raw.bus == BusState::kPassive) {
    global.set(Limit::kCanErrorPassive);
    drives_no_fault = false;
    if (!st.previous_global_limits.test(Limit::kCanErrorPassive)) {
      t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kCanErrorPassive), -1, -1,
             static_cast<double>(raw.bus), 0.0);
    }
  }

  // S11: every overrun is counted and logged; N consecutive or a share above the limit latch.
  // A single isolated overrun never latches, whatever the rate (S11's first sentence).
  if (raw.previous_tick_overran) {
    ++st.consecutive_overruns;
    ++st.overruns_total;
    global.set(Limit::kOverrunCounted);
    t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kOverrunCounted), -1, -1,
           static_cast<double>(st.overruns_total), 0.0);
  } else {
    st.consecutive_overruns = 0;
  }
  window_.add(raw.previous_tick_overran ? 1u : 0u, 1u, st.overruns);
  {
    const auto in_window = WindowCounter::numerator_sum(st.overruns);
    const double allowed = config_.overrun_share_limit * ticks_per_s_;
    if (st.consecutive_overruns >= config_.overrun_consecutive_limit) {
      raise(Fault::kDeadlineOverrun, -1, -1, static_cast<double>(st.consecutive_overruns),
            static_cast<double>(config_.overrun_consecutive_limit));
    } else if (in_window >= 2 && static_cast<double>(in_window) > allowed) {
      raise(Fault::kDeadlineOverrun, -1, -1, static_cast<double>(in_window), allowed);
    }
  }

  // S27: trunk; a latching fault only while assisting, a condition (blocking reset) always.
  const bool trunk_ok = in.trunk_valid &&
                        std::fabs(in.trunk_rate_rad_s) <= trunk_rate_limit_rad_s_ &&
                        std::fabs(in.trunk_tilt_rad) <= trunk_tilt_limit_rad_;
  if (in.trunk_valid && !trunk_ok) {
    const bool rate_bad = !(std::fabs(in.trunk_rate_rad_s) <= trunk_rate_limit_rad_s_);
    raise(Fault::kTrunkAbnormal, -1, static_cast<int>(index(DeviceId::kTorso)),
          rate_bad ? in.trunk_rate_rad_s : in.trunk_tilt_rad,
          rate_bad ? trunk_rate_limit_rad_s_ : trunk_tilt_limit_rad_, st.mode == Mode::kAssist);
  }

  // Per side checks (S3, S7, S9 hard, S2) before any torque is shaped.
  std::array<LimiterInput, kSideCount> lim_in{};
  bool angles_ok = true;
  bool sign_ok = true;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const SideInput& si = in.sides[s];
    const ActuatorFeedback& fb = raw.actuators[s];
    const int side = static_cast<int>(s);
    LimiterInput& li = lim_in[s];
    li.desired_nm = si.torque_desired_nm;
    li.angles_valid = si.angles_valid;
    li.hip_flexion_rad = si.hip_flexion_rad;
    li.hip_flexion_velocity_rad_s = si.hip_flexion_velocity_rad_s;
    li.drive_present = fb.present;
    li.drive_temperature_c = fb.temperature_c;
    li.feedback_fresh = fb.fresh;
    li.measured_torque_nm = fb.torque_nm;
    if (!std::isfinite(si.sign_check_torque_nm)) {
      raise(Fault::kTorqueNonFinite, side, -1, si.sign_check_torque_nm, 0.0);
    }
    LimiterChecks c;
    limiter_.check(li, st.limiters[s], c);
    if (c.non_finite) raise(Fault::kTorqueNonFinite, side, -1, c.non_finite_value, 0.0);
    if (!fb.present) continue;
    angles_ok = angles_ok && si.angles_valid && std::isfinite(si.hip_flexion_rad) &&
                std::isfinite(si.hip_flexion_velocity_rad_s);
    sign_ok = sign_ok && si.sign_check_passed;
    if (c.range_of_motion) {
      raise(Fault::kRangeOfMotion, side, -1, c.range_of_motion_rad, c.range_of_motion_limit_rad,
            st.mode == Mode::kAssist);
    }
    if (c.over_temperature) {
      raise(Fault::kDriveOverTemperature, side, -1, c.temperature_c,
            config_.drive_temperature_limit_c);
    }
    if (c.over_torque) {
      raise(Fault::kMeasuredOverTorque, side, -1, c.measured_torque_nm,
            config_.measured_torque_factor * config_.torque_max_nm);
    }
    if (st.mode == Mode::kAssist) {
      if (!fb.enabled) raise(Fault::kDriveNotEnabled, side, -1, 0.0, 1.0);
      if (!si.angles_valid) {
        raise(Fault::kOrientationInvalid, side, static_cast<int>(index(thigh_of(Side(s)))), 0.0,
              1.0);
      }
    }
  }

  // S18: time without the operator link.
  st.link_lost_s = raw.op.link_alive ? 0.0 : st.link_lost_s + period_s_;

  // S25: the named pre-assist checks, every tick.
  PreAssistFailures failures;
  if (!config_problem_.empty()) failures.set(PreAssistCheck::kConfigValid);
  if (st.latched.any() || t.conditions.any()) failures.set(PreAssistCheck::kNoFault);
  if (!imus_fresh || !drives_fresh) failures.set(PreAssistCheck::kDevicesFresh);
  if (!imus_consistent) failures.set(PreAssistCheck::kDevicesConsistent);
  if (!in.calibration_done) failures.set(PreAssistCheck::kCalibrationDone);
  if (!any_drive || !drives_enabled_fb) failures.set(PreAssistCheck::kDrivesEnabled);
  if (!drives_no_fault) failures.set(PreAssistCheck::kDrivesNoFault);
  if (!sign_ok) failures.set(PreAssistCheck::kSignCheckPassed);
  if (!angles_ok) failures.set(PreAssistCheck::kAnglesValid);
  if (!raw.op.link_alive) failures.set(PreAssistCheck::kOperatorLink);
  if (!trunk_ok) failures.set(PreAssistCheck::kTrunkUpright);

  // Mode machine (S13, S14, S16).
  const bool reset_edge = raw.op.reset && !st.previous_reset;
  const bool calibrate_edge = raw.op.calibrate && !st.previous_calibrate;
  const bool assist_edge = raw.op.assist && !st.previous_assist;
  st.previous_reset = raw.op.reset;
  st.previous_calibrate = raw.op.calibrate;
  st.previous_assist = raw.op.assist;
  if (!raw.op.assist) st.assist_armed = true;

  if (st.latched.any()) {
    if (st.mode != Mode::kFault) {
      transition(t, Mode::kFault, static_cast<double>(st.latched.bits()));
    } else if (reset_edge) {
      if (t.conditions.none()) {
        st.latched = FaultSet{};
        transition(t, Mode::kCalibrating, 0.0);
      } else {
        refuse(t, Mode::kCalibrating, static_cast<double>(t.conditions.bits()));
      }
    }
    if (assist_edge) refuse(t, Mode::kAssist, static_cast<double>(failures.bits()));
    if (calibrate_edge && st.mode == Mode::kFault) {
      refuse(t, Mode::kCalibrating, static_cast<double>(st.latched.bits()));
    }
  } else {
    if (reset_edge) refuse(t, Mode::kCalibrating, 0.0);  // nothing to reset
    switch (st.mode) {
      case Mode::kBoot:
        if (config_problem_.empty() && imus_fresh) {
          transition(t, Mode::kCalibrating, 0.0);
        } else if (calibrate_edge) {
          refuse(t, Mode::kCalibrating, imus_fresh ? 0.0 : 1.0);
        }
        if (assist_edge) refuse(t, Mode::kAssist, static_cast<double>(failures.bits()));
        break;
      case Mode::kCalibrating:
        if (!in.calibration_done) st.calibration_restarted = true;
        if (st.calibration_restarted && in.calibration_done) {
          transition(t, Mode::kStandby, 0.0);
        }
        if (assist_edge) refuse(t, Mode::kAssist, static_cast<double>(failures.bits()));
        if (calibrate_edge) refuse(t, Mode::kCalibrating, 0.0);
        break;
      case Mode::kStandby:
        if (calibrate_edge) {
          transition(t, Mode::kCalibrating, 0.0);
        } else if (raw.op.assist && st.assist_armed && failures.none()) {
          transition(t, Mode::kAssist, 0.0);
        } else if (assist_edge) {
          refuse(t, Mode::kAssist, static_cast<double>(failures.bits()));
        }
        break;
      case Mode::kAssist:
        if (calibrate_edge) refuse(t, Mode::kCalibrating, 0.0);
        if (!raw.op.assist) st.stopping = true;
        if (st.link_lost_s > config_.operator_link_timeout_s) {
          st.stopping = true;
          st.link_ramp_down = true;
        }
        break;
      case Mode::kFault:  // unreachable without a latched fault
        break;
    }
  }
  out.pre_assist_failures = failures;

  // S5, S18, S26: the scale of assistance per side.
  const double ramp_step = period_s_ / config_.ramp_time_s;
  if (st.mode == Mode::kAssist && st.link_ramp_down) {
    st.link_factor = std::max(0.0, st.link_factor - ramp_step);
  }
  std::array<LimiterSettings, kSideCount> settings{};
  std::array<LimitSet, kSideCount> extra{};
  std::array<std::array<double, 2>, kSideCount> extra_walk{};
  for (std::size_t s = 0; s < kSideCount; ++s) {
    LimiterSettings& ls = settings[s];
    const SideInput& si = in.sides[s];
    if (!raw.actuators[s].present || st.latched.any() || st.mode == Mode::kBoot ||
        st.mode == Mode::kCalibrating || st.mode == Mode::kFault) {
      ls.zero = true;
      continue;
    }
    if (st.mode == Mode::kStandby) {
      lim_in[s].desired_nm = si.sign_check_torque_nm;
      ls.magnitude_max_nm = config_.sign_check_torque_nm;
      ls.scale = 1.0;
      continue;
    }
    // Assist. S26: walking with confidence and a plausible stride.
    const double ratio =
        si.stride_period_estimate_s > 0.0 ? si.stride_period_s / si.stride_period_estimate_s : NAN;
    // Without valid trunk figures the S27 fall detector is blind: no assistance either.
    const bool gait_ok = si.walking && si.phase_confidence >= config_.phase_confidence_min &&
                         ratio >= config_.stride_period_ratio_min &&
                         ratio <= config_.stride_period_ratio_max && in.trunk_valid;
    if (!gait_ok) {
      st.ramp[s] = 0.0;
      extra[s].set(Limit::kNotWalking);
      const bool confidence_low = !(si.phase_confidence >= config_.phase_confidence_min);
      if (!in.trunk_valid) {
        extra_walk[s] = {0.0, 1.0};  // value 0 / threshold 1: trunk_valid false
      } else {
        extra_walk[s] = {confidence_low ? si.phase_confidence : ratio,
                         confidence_low ? config_.phase_confidence_min
                                        : (ratio < config_.stride_period_ratio_min
                                               ? config_.stride_period_ratio_min
                                               : config_.stride_period_ratio_max)};
      }
    } else if (raw.op.link_alive && !st.stopping && mode_at_start == Mode::kAssist) {
      // The entry tick commands zero; every later tick adds T / ramp_time_s.
      st.ramp[s] = std::min(1.0, st.ramp[s] + ramp_step);
    }
    if (gait_ok && st.ramp[s] < 1.0 && !st.stopping) extra[s].set(Limit::kRamp);
    if (st.link_ramp_down) extra[s].set(Limit::kLinkLossRamp);
    ls.magnitude_max_nm = config_.torque_max_nm;
    ls.scale = (st.stopping && !st.link_ramp_down) ? 0.0 : st.ramp[s] * st.link_factor;
  }

  // The limiter (S1, S4, S5, S6, S8, S9) and the fault reaction (S13).
  for (std::size_t s = 0; s < kSideCount; ++s) {
    LimiterResult r;
    limiter_.shape(lim_in[s], settings[s], st.limiters[s], r);
    out.torque_command_nm[s] = r.command_nm;
    LimitSet limits = r.limits;
    limits.merge(extra[s]);
    out.side_limits[s] = limits;
    out.limits.merge(limits);
    // S31: every limit activation (rising edge per side) with its value.
    const LimitSet rising{
        static_cast<LimitSet::Bits>(limits.bits() & ~st.previous_side_limits[s].bits())};
    for (std::size_t b = 0; b < kLimitBitCount; ++b) {
      const auto l = static_cast<Limit>(1u << b);
      if (!rising.test(l)) continue;
      double value = r.value[b];
      double threshold = r.threshold[b];
      if (l == Limit::kNotWalking) {
        value = extra_walk[s][0];
        threshold = extra_walk[s][1];
      } else if (l == Limit::kRamp) {
        value = st.ramp[s];
        threshold = 1.0;
      } else if (l == Limit::kLinkLossRamp) {
        value = st.link_lost_s;
        threshold = config_.operator_link_timeout_s;
      }
      t.emit(EventKind::kLimit, static_cast<std::uint64_t>(l), static_cast<int>(s), -1, value,
             threshold);
    }
    st.previous_side_limits[s] = limits;
  }

  // assist → standby once the wind-down reached zero on both hips.
  if (st.mode == Mode::kAssist && st.stopping && out.torque_command_nm[0] == 0.0 &&
      out.torque_command_nm[1] == 0.0) {
    transition(t, Mode::kStandby, st.link_ramp_down ? 1.0 : 0.0);
  }

  out.limits.merge(global);
  st.previous_global_limits = global;
  out.mode = st.mode;
  out.faults = st.latched;
  out.conditions = t.conditions;
  out.drives_enabled = st.latched.none() && (st.mode == Mode::kStandby || st.mode == Mode::kAssist);
  st.events_total += out.event_count;
}

// rt-safe
void publish(const SupervisorOutput& from, TickOutput& to) noexcept {
  to.mode = from.mode;
  to.faults = from.faults;
  to.limits = from.limits;
  to.drives_enabled = from.drives_enabled;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    to.legs[s].torque_command_nm = from.torque_command_nm[s];
  }
  std::size_t n = 0;
  std::uint32_t dropped = 0;
  for (std::size_t i = 0; i < from.event_count; ++i) {
    if (n < kMaxEventsPerTick) {
      to.events[n++] = from.events[i];
    } else {
      ++dropped;
    }
  }
  to.event_count = static_cast<std::uint8_t>(n);
  to.events_dropped = dropped;
}

}  // namespace hesa::safety

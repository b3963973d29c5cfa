// The supervisor's checks, in the order step() runs them: each one raises the faults and sets
// the limits of its requirements, and records in the Tick what the pre-assist checks need.
#include <cmath>

#include "common/units.hpp"
#include "safety/supervisor.hpp"
#include "safety/supervisor_tick.hpp"

namespace hesa::safety {

// rt-safe
void Supervisor::check_config_and_stop(const TickInput& raw, Tick& t) noexcept {
  // S34 as seen here: the config (and T) the supervisor was built with.
  if (!config_problem_.empty()) t.raise(Fault::kConfigInvalid, -1, -1, 0.0, 0.0);
  // S16: emergency stop, from any mode, zero in this tick.
  if (raw.op.emergency_stop) t.raise(Fault::kEmergencyStop, -1, -1, 1.0, 0.0);
}

// rt-safe. S12, S19–S24: every present IMU.
void Supervisor::check_imus(const TickInput& raw, const SupervisorInput& in, Tick& t) noexcept {
  SupervisorState& st = state_;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const DeviceHealth& h = in.devices[d];
    if (!h.present) {
      st.previous_disagreement_warning[d] = false;
      continue;
    }
    DeviceVerdict v;
    monitor_.update(raw.devices[d], h, raw.stamp_ns, st.mode != Mode::kBoot, st.devices[d], v);
    const int dev = static_cast<int>(d);
    t.imus_fresh = t.imus_fresh && v.fresh;
    if (v.stale) {
      t.raise(Fault::kImuStale, -1, dev, v.age_s, config_.stream_timeout_s, EventCause::kStreamAge,
              kNoSample);
    }
    if (v.stuck) {
      t.raise(Fault::kImuStale, -1, dev, static_cast<double>(st.devices[d].stuck_run),
              static_cast<double>(config_.stuck_samples_limit), EventCause::kStuck, v.stuck_sample);
    }
    if (v.non_finite) {
      t.raise(Fault::kImuStale, -1, dev, NAN, 0.0, EventCause::kNonFinite, v.non_finite_sample);
    }
    if (v.bad_timestamp) {
      t.raise(Fault::kBadTimestamp, -1, dev, v.bad_timestamp_step_s, config_.timestamp_jump_limit_s,
              EventCause::kNone, v.bad_timestamp_sample);
    }
    if (v.sample_loss) {
      t.raise(Fault::kSampleLoss, -1, dev, static_cast<double>(v.largest_gap),
              static_cast<double>(config_.lost_samples_burst_limit), EventCause::kNone,
              v.sample_loss_sample);
    }
    if (v.saturated) {
      t.raise(Fault::kImuSaturated, -1, dev, v.saturation_share, config_.saturation_share_limit,
              EventCause::kNone, v.last_sample);
    }
    const bool accel_disagrees =
        !(v.disagreement_accel_m_s2 <= config_.chip_disagreement_accel_m_s2);
    const double disagreement =
        accel_disagrees ? v.disagreement_accel_m_s2 : v.disagreement_gyro_rad_s;
    const double disagreement_limit = accel_disagrees
                                          ? config_.chip_disagreement_accel_m_s2
                                          : deg_to_rad(config_.chip_disagreement_gyro_deg_s);
    const EventCause disagreement_cause = accel_disagrees ? EventCause::kAccel : EventCause::kGyro;
    if (v.disagreement) {
      t.raise(Fault::kChipDisagreement, -1, dev, disagreement, disagreement_limit,
              disagreement_cause, v.last_sample);
    }
    if (v.disagreement_warning) {
      t.global.set(Limit::kChipDisagreementWarning);
      if (!st.previous_disagreement_warning[d]) {
        const std::uint8_t before = t.out->event_count;
        t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kChipDisagreementWarning), -1,
               dev, disagreement, disagreement_limit);
        if (t.out->event_count > before) {
          t.out->events[before].cause = disagreement_cause;
          t.out->events[before].sample = v.last_sample;
        }
      }
    }
    st.previous_disagreement_warning[d] = v.disagreement_warning;
    if (v.orientation_invalid) {
      t.raise(Fault::kOrientationInvalid, -1, dev, v.quaternion_norm_error,
              config_.quaternion_norm_error_limit, EventCause::kNone, v.last_sample);
    }
    t.imus_consistent = t.imus_consistent && h.orientation_initialised && !v.orientation_invalid &&
                        !v.disagreement_warning && !v.saturated && !v.stuck && !v.non_finite;
  }
}

// rt-safe. S12 (drives), S30, S29. The feedback watchdog runs while the drives are kept
// enabled (the previous tick's decision: standby or assist, nothing latched): a disabled drive
// may fall silent (an AK drive out of motor mode only answers commands), so while disabled the
// watchdog forgets it and re-arms at its first reply after the next enable. Otherwise a fault
// would leave a stale-feedback condition that no reset could ever clear (S14).
void Supervisor::check_drives(const TickInput& raw, Tick& t) noexcept {
  SupervisorState& st = state_;
  const bool drives_kept_enabled =
      st.latched.none() && (st.mode == Mode::kStandby || st.mode == Mode::kAssist);
  std::uint64_t rejected = 0;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const ActuatorFeedback& fb = raw.actuators[s];
    if (!fb.present) continue;
    t.any_drive = true;
    const int side = static_cast<int>(s);
    if (!drives_kept_enabled) st.actuator_seen[s] = false;
    if (fb.fresh && drives_kept_enabled) {
      st.actuator_seen[s] = true;
      st.actuator_last_fresh_ns[s] = fb.stamp_ns;
    }
    const std::int64_t age_ns = raw.stamp_ns - st.actuator_last_fresh_ns[s];
    const bool fresh = st.actuator_seen[s] && age_ns <= stream_timeout_ns_;
    t.drives_fresh = t.drives_fresh && fresh;
    if (st.actuator_seen[s] && !fresh) {
      t.raise(Fault::kActuatorFeedbackStale, side, -1, ns_to_s(age_ns), config_.stream_timeout_s,
              EventCause::kStreamAge, kNoSample);
    }
    if (fb.drive_fault) {
      t.raise(Fault::kDriveFault, side, -1, static_cast<double>(fb.error_code), 0.0);
      t.drives_no_fault = false;
    }
    t.drives_enabled = t.drives_enabled && fb.enabled;
    rejected += fb.rejected_frames;
  }
  st.rejected_frames_total += rejected;
  window_.add(rejected, 0, st.rejected_frames);
  const auto in_window = WindowCounter::numerator_sum(st.rejected_frames);
  if (in_window > static_cast<std::uint64_t>(config_.rejected_frames_limit_per_s)) {
    t.raise(Fault::kCanFrameRejected, -1, -1, static_cast<double>(in_window),
            static_cast<double>(config_.rejected_frames_limit_per_s));
  }
}

// rt-safe. S28.
void Supervisor::check_bus(const TickInput& raw, Tick& t) noexcept {
  if (raw.bus == BusState::kBusOff || raw.bus == BusState::kRestarted) {
    t.raise(Fault::kCanBusOff, -1, -1, static_cast<double>(raw.bus), 0.0);
    t.drives_no_fault = false;
  } else if (raw.bus == BusState::kPassive) {
    t.global.set(Limit::kCanErrorPassive);
    t.drives_no_fault = false;
    if (!state_.previous_global_limits.test(Limit::kCanErrorPassive)) {
      t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kCanErrorPassive), -1, -1,
             static_cast<double>(raw.bus), 0.0);
    }
  }
}

// rt-safe. S11: every overrun is counted and logged; N consecutive or a share above the limit
// latch. A single isolated overrun never latches, whatever the rate (S11's first sentence).
void Supervisor::check_overruns(const TickInput& raw, Tick& t) noexcept {
  SupervisorState& st = state_;
  if (raw.previous_tick_overran) {
    ++st.consecutive_overruns;
    ++st.overruns_total;
    t.global.set(Limit::kOverrunCounted);
    t.emit(EventKind::kLimit, static_cast<std::uint64_t>(Limit::kOverrunCounted), -1, -1,
           static_cast<double>(st.overruns_total), 0.0);
  } else {
    st.consecutive_overruns = 0;
  }
  window_.add(raw.previous_tick_overran ? 1u : 0u, 1u, st.overruns);
  const auto in_window = WindowCounter::numerator_sum(st.overruns);
  const double allowed = config_.overrun_share_limit * ticks_per_s_;
  if (st.consecutive_overruns >= config_.overrun_consecutive_limit) {
    t.raise(Fault::kDeadlineOverrun, -1, -1, static_cast<double>(st.consecutive_overruns),
            static_cast<double>(config_.overrun_consecutive_limit), EventCause::kConsecutive,
            kNoSample);
  } else if (in_window >= 2 && static_cast<double>(in_window) > allowed) {
    t.raise(Fault::kDeadlineOverrun, -1, -1, static_cast<double>(in_window), allowed,
            EventCause::kShare, kNoSample);
  }
}

// rt-safe. S27: trunk; a latching fault only while assisting, a condition (blocking reset)
// always.
void Supervisor::check_trunk(const SupervisorInput& in, Tick& t) noexcept {
  t.trunk_ok = in.trunk_valid && std::fabs(in.trunk_rate_rad_s) <= trunk_rate_limit_rad_s_ &&
               std::fabs(in.trunk_tilt_rad) <= trunk_tilt_limit_rad_;
  if (in.trunk_valid && !t.trunk_ok) {
    const bool rate_bad = !(std::fabs(in.trunk_rate_rad_s) <= trunk_rate_limit_rad_s_);
    t.raise(Fault::kTrunkAbnormal, -1, static_cast<int>(index(DeviceId::kTorso)),
            rate_bad ? in.trunk_rate_rad_s : in.trunk_tilt_rad,
            rate_bad ? trunk_rate_limit_rad_s_ : trunk_tilt_limit_rad_,
            rate_bad ? EventCause::kTrunkRate : EventCause::kTrunkTilt, kNoSample,
            state_.mode == Mode::kAssist);
  }
}

// rt-safe. Per side checks (S3, S7, S9 hard, S2) before any torque is shaped.
void Supervisor::check_sides(const TickInput& raw, const std::array<LegState, kSideCount>& legs,
                             Tick& t) noexcept {
  SupervisorState& st = state_;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const LegState& leg = legs[s];
    const ActuatorFeedback& fb = raw.actuators[s];
    const int side = static_cast<int>(s);
    if (!std::isfinite(leg.sign_check_torque_nm)) {
      t.raise(Fault::kTorqueNonFinite, side, -1, leg.sign_check_torque_nm, 0.0);
    }
    LimiterChecks c;
    limiter_.check(LimiterInput{leg, fb, leg.torque_desired_nm}, st.limiters[s], c);
    if (c.non_finite) t.raise(Fault::kTorqueNonFinite, side, -1, c.non_finite_value, 0.0);
    if (!fb.present) continue;
    t.angles_ok = t.angles_ok && leg.angles_valid && std::isfinite(leg.hip_flexion_rad) &&
                  std::isfinite(leg.hip_flexion_velocity_rad_s);
    t.sign_ok = t.sign_ok && leg.sign_check_passed;
    if (c.range_of_motion) {
      t.raise(Fault::kRangeOfMotion, side, -1, c.range_of_motion_rad, c.range_of_motion_limit_rad,
              st.mode == Mode::kAssist);
    }
    if (c.over_temperature) {
      t.raise(Fault::kDriveOverTemperature, side, -1, c.temperature_c,
              config_.drive_temperature_limit_c);
    }
    if (c.over_torque) {
      t.raise(Fault::kMeasuredOverTorque, side, -1, c.measured_torque_nm,
              config_.measured_torque_factor * config_.torque_max_nm);
    }
    if (st.mode == Mode::kAssist) {
      if (!fb.enabled) t.raise(Fault::kDriveNotEnabled, side, -1, 0.0, 1.0);
      if (!leg.angles_valid) {
        t.raise(Fault::kOrientationInvalid, side, static_cast<int>(index(thigh_of(Side(s)))), 0.0,
                1.0);
      }
    }
  }
}

// rt-safe. S25: the named pre-assist checks, every tick.
void Supervisor::check_pre_assist(const TickInput& raw, const SupervisorInput& in,
                                  Tick& t) noexcept {
  PreAssistFailures& f = t.failures;
  if (!config_problem_.empty()) f.set(PreAssistCheck::kConfigValid);
  if (state_.latched.any() || t.conditions.any()) f.set(PreAssistCheck::kNoFault);
  if (!t.imus_fresh || !t.drives_fresh) f.set(PreAssistCheck::kDevicesFresh);
  if (!t.imus_consistent) f.set(PreAssistCheck::kDevicesConsistent);
  if (!in.calibration_done) f.set(PreAssistCheck::kCalibrationDone);
  if (!t.any_drive || !t.drives_enabled) f.set(PreAssistCheck::kDrivesEnabled);
  if (!t.drives_no_fault) f.set(PreAssistCheck::kDrivesNoFault);
  if (!t.sign_ok) f.set(PreAssistCheck::kSignCheckPassed);
  if (!t.angles_ok) f.set(PreAssistCheck::kAnglesValid);
  if (!raw.op.link_alive) f.set(PreAssistCheck::kOperatorLink);
  if (!t.trunk_ok) f.set(PreAssistCheck::kTrunkUpright);
}

}  // namespace hesa::safety

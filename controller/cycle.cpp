#include "controller/cycle.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hesa::controller {

void describe_estimation(schema::Section& s, CycleConfig& c) {
  s.choice("alignment_mode", c.alignment_mode, {"standing", "walking"},
           "standing: calibrate standing still, then the first strides; walking: no standing "
           "period, find the segment axes from walking alone",
           0);
  describe(s, c.estimation);
}

Cycle::Cycle(const CycleConfig& config)
    : config_(config),
      body_(config.estimation, config.calibration, config.devices_present),
      gait_{estimation::GaitPhaseEstimator(config.gait),
            estimation::GaitPhaseEstimator(config.gait)},
      assist_(config.assist, config.wearer_mass_kg, config.period_s),
      sign_check_(config.safety.sign_check_torque_nm, config.safety.sign_check_duration_s),
      supervisor_(config.safety, config.period_s),
      assist_problem_(validate(config.assist, config.safety.ramp_time_s)) {}

std::string Cycle::config_problem() const {
  if (!supervisor_.config_valid()) return supervisor_.config_problem();
  return assist_problem_;
}

void Cycle::request_assist_parameters(const AssistConfig& next) noexcept {
  assist_.request_parameters(next);
}

void Cycle::step(const TickInput& in, TickOutput& out) noexcept {
  const double dt_s = state_.has_stamp
                          ? std::clamp(ns_to_s(in.stamp_ns - state_.last_stamp_ns), 1e-6, 1.0)
                          : config_.period_s;
  state_.last_stamp_ns = in.stamp_ns;
  state_.has_stamp = true;

  // Calibration follows the supervisor's mode of the previous tick.
  if (state_.mode == Mode::kCalibrating && !state_.calibration_started) {
    if (static_cast<AlignmentMode>(config_.alignment_mode) == AlignmentMode::kWalking) {
      body_.begin_walking_alignment();
    } else {
      body_.begin_standing_calibration();
    }
    sign_check_.reset();
    state_.calibration_started = true;
  } else if (state_.mode != Mode::kCalibrating) {
    state_.calibration_started = false;
  }

  // 1. estimate
  sin_ = safety::SupervisorInput{};
  sin_.tick = state_.tick;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    auto& health = sin_.devices[d];
    health.present = config_.devices_present[d];
    if (!health.present) continue;
    const auto id = static_cast<DeviceId>(d);
    const DeviceBatch& batch = in.devices[d];
    double accel_dis = 0.0;
    double gyro_dis = 0.0;
    std::uint16_t saturated = 0;
    for (std::uint8_t k = 0; k < batch.count && k < kMaxSamplesPerTick; ++k) {
      body_.update_device(batch.samples[k], config_.units);
      const auto& ds = body_.device(id).state();
      if (ds.flags.test(estimation::DeviceFlag::kSaturated)) ++saturated;
      accel_dis = std::max(accel_dis, ds.accel_disagreement_m_s2);
      gyro_dis = std::max(gyro_dis, ds.gyro_disagreement_rad_s);
    }
    const auto& ds = body_.device(id).state();
    health.saturated_samples = saturated;
    health.chip_disagreement_accel_m_s2 = accel_dis;
    health.chip_disagreement_gyro_rad_s = gyro_dis;
    health.orientation_initialised =
        ds.accepted_samples > 0 && !ds.flags.test(estimation::DeviceFlag::kOrientationInvalid);
    health.orientation_wxyz = {ds.sensor_to_world.w(), ds.sensor_to_world.x(),
                               ds.sensor_to_world.y(), ds.sensor_to_world.z()};
    health.orientation_plausible = true;
  }
  body_.update(in.stamp_ns);

  out.tick = state_.tick;
  out.stamp_ns = in.stamp_ns;
  body_.fill(out.legs);
  const auto phase = body_.state().phase;
  const bool calibrated = phase == estimation::CalibrationPhase::kLearningFlexionAxis ||
                          phase == estimation::CalibrationPhase::kAligned;
  sin_.calibration_done = calibrated;
  if (config_.devices_present[index(DeviceId::kTorso)] && calibrated) {
    const auto& torso = body_.device(DeviceId::kTorso).state();
    sin_.trunk_valid = true;
    sin_.trunk_rate_rad_s = torso.measurement.gyro_rad_s.norm();
    // Tilt: angle between the torso's superior axis (segment y) and world up.
    const Vec3 up_in_world = body_.segment_to_world(DeviceId::kTorso) * Vec3::UnitY();
    sin_.trunk_tilt_rad = std::acos(std::clamp(up_in_world.z(), -1.0, 1.0));
  }

  // 2. phase
  std::array<LegAssistInput, kSideCount> legs{};
  for (std::size_t i = 0; i < kSideCount; ++i) {
    LegState& leg = out.legs[i];
    auto& g = gait_[i];
    if (leg.present && leg.angles_valid) {
      const auto& p = g.update(leg.hip_flexion_rad, leg.hip_flexion_velocity_rad_s, dt_s);
      leg.phase_valid = p.valid;
      leg.gait_phase = p.valid ? p.phase : 0.0;
      leg.stride_frequency_hz = p.frequency_hz;
      leg.phase_confidence = p.confidence;
      leg.walking = p.walking;
      legs[i].heel_strike = (p.events & static_cast<std::uint8_t>(
                                            estimation::GaitEvent::kHeelStrike)) != 0;
    } else {
      g.reset();
      leg.phase_valid = false;
      leg.gait_phase = 0.0;
      leg.walking = false;
      leg.phase_confidence = 0.0;
      leg.stride_frequency_hz = 0.0;
    }
    legs[i].present = leg.present;
    legs[i].angles_valid = leg.angles_valid;
    legs[i].hip_flexion_rad = leg.hip_flexion_rad;
    legs[i].phase_valid = leg.phase_valid;
    legs[i].gait_phase = leg.gait_phase;
    legs[i].phase_confidence = leg.phase_confidence;
    legs[i].walking = leg.walking;
  }

  // 3. control
  std::array<double, kSideCount> desired{};
  assist_.step(legs, state_.mode == Mode::kAssist, desired);
  std::array<double, kSideCount> sign_request{};
  sign_check_.step(state_.mode == Mode::kStandby && calibrated, in.actuators, dt_s,
                   sign_request);

  // 4. safety
  for (std::size_t i = 0; i < kSideCount; ++i) {
    auto& si = sin_.sides[i];
    const LegState& leg = out.legs[i];
    const auto& es = gait_[i].events().state();
    si.angles_valid = leg.angles_valid;
    si.hip_flexion_rad = leg.hip_flexion_rad;
    si.hip_flexion_velocity_rad_s = leg.hip_flexion_velocity_rad_s;
    si.walking = leg.walking;
    si.phase_confidence = leg.phase_confidence;
    si.stride_period_s = es.last_stride_period_s;
    si.stride_period_estimate_s = es.stride_period_s;
    si.torque_desired_nm = desired[i];
    si.sign_check_torque_nm = sign_request[i];
    si.sign_check_passed = sign_check_.passed(static_cast<Side>(i));
  }
  supervisor_.step(in, sin_, sout_);
  safety::publish(sout_, out);
  last_failures_ = sout_.pre_assist_failures;
  for (std::size_t i = 0; i < kSideCount; ++i) {
    out.legs[i].torque_desired_nm = desired[i];
    out.legs[i].torque_command_nm = sout_.torque_command_nm[i];
    out.legs[i].torque_measured_nm = in.actuators[i].torque_nm;
    out.legs[i].drive_temperature_c = in.actuators[i].temperature_c;
    state_.torque_command_nm[i] = sout_.torque_command_nm[i];
  }
  state_.mode = sout_.mode;
  ++state_.tick;
}

}  // namespace hesa::controller

// A simulated tick loop around the Supervisor: three streaming yIMUs, two drives that follow
// the enable command, an estimator that reports calibration after a few ticks in calibrating,
// and a walking wearer. Tests change the fields they care about between steps.
#pragma once

#include <cmath>
#include <cstdint>

#include "common/units.hpp"
#include "safety/safety_config.hpp"
#include "safety/supervisor.hpp"

namespace hesa::safety::testing {

/// The SAFETY.md defaults (the shipped config/hesa.yaml values), temperatures for a small drive.
inline SafetyConfig default_config() {
  SafetyConfig c;
  c.torque_max_nm = 12.0;
  c.measured_torque_factor = 1.15;
  c.measured_torque_ticks = 3;
  c.torque_rate_max_nm_s = 150.0;
  c.ramp_time_s = 0.5;
  c.flexion_soft_limit_deg = 100.0;
  c.extension_soft_limit_deg = 40.0;
  c.range_of_motion_margin_deg = 5.0;
  c.hip_speed_limit_deg_s = 450.0;
  c.drive_temperature_derate_start_c = 60.0;
  c.drive_temperature_limit_c = 80.0;
  c.sign_check_torque_nm = 1.0;
  c.sign_check_duration_s = 0.2;
  c.overrun_consecutive_limit = 2;
  c.overrun_share_limit = 0.001;
  c.stream_timeout_s = 0.020;
  c.operator_link_timeout_s = 1.0;
  c.timestamp_jump_limit_s = 1.0;
  c.lost_samples_burst_limit = 3;
  c.stuck_samples_limit = 100;
  c.saturation_share_limit = 0.5;
  c.chip_disagreement_accel_m_s2 = 2.0;
  c.chip_disagreement_gyro_deg_s = 20.0;
  c.chip_disagreement_time_s = 0.050;
  c.quaternion_norm_error_limit = 0.01;
  c.phase_confidence_min = 0.5;
  c.stride_period_ratio_min = 0.7;
  c.stride_period_ratio_max = 1.3;
  c.trunk_rate_limit_deg_s = 47.0;
  c.trunk_tilt_limit_deg = 25.0;
  c.rejected_frames_limit_per_s = 10;
  return c;
}

struct Harness {
  explicit Harness(const SafetyConfig& config = default_config(), double period = 0.001)
      : cfg(config), T(period), sup(config, period) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      in.devices[d].present = true;
      in.devices[d].orientation_initialised = true;
      stream[d] = true;
    }
    for (std::size_t s = 0; s < kSideCount; ++s) {
      raw.actuators[s].present = true;
      raw.actuators[s].temperature_c = 30.0;
      LegState& si = legs[s];
      si.angles_valid = true;
      si.hip_flexion_rad = 0.2;
      si.hip_flexion_velocity_rad_s = 1.0;
      si.walking = true;
      si.phase_confidence = 0.9;
      si.stride_period_s = 1.0;
      si.stride_period_estimate_s = 1.0;
      si.torque_desired_nm = 5.0;
      si.sign_check_passed = true;
    }
    in.trunk_valid = true;
  }

  /// One tick: time advances by T, each streaming device delivers one fresh sample, each drive
  /// replies (enabled as commanded last tick, measuring the last command), then step().
  void step() {
    now_ns += s_to_ns(T);
    raw.stamp_ns = now_ns;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      DeviceBatch& b = raw.devices[d];
      if (!stream[d]) {
        b.count = 0;
        continue;
      }
      b.count = 1;
      DeviceSample& s = b.samples[0];
      s.stamp_ns = now_ns + stamp_offset_ns[d];
      s.seq = static_cast<std::uint16_t>(seq[d] + 1u + seq_skip[d]);
      seq_skip[d] = 0;
      seq[d] = s.seq;
      s.device = static_cast<DeviceId>(d);
      s.has_chip2 = true;
      if (!freeze[d]) {
        ++counter[d];
        const double n = static_cast<double>(counter[d] % 7);
        s.chip1.accel = {0.1 * n, 9.81, 0.0};
        s.chip1.gyro = {0.01 * n, 0.0, 0.02};
        s.chip2 = s.chip1;
      }
    }
    for (std::size_t s = 0; s < kSideCount; ++s) {
      ActuatorFeedback& fb = raw.actuators[s];
      if (!fb.present) continue;
      fb.fresh = drive_replies[s];
      if (drive_replies[s]) fb.stamp_ns = now_ns;
      if (drive_follows) {
        fb.enabled = out.drives_enabled;
        fb.torque_nm = out.torque_command_nm[s];
      }
    }
    // Estimation's standing calibration: restarts when it sees calibrating, done 10 ticks later.
    if (out.mode == Mode::kCalibrating) {
      in.calibration_done = ticks_calibrating >= 10;
      ++ticks_calibrating;
    } else {
      ticks_calibrating = 0;
    }
    in.tick = tick++;
    sup.step(raw, in, legs, out);
  }

  void steps(int n) {
    for (int i = 0; i < n; ++i) step();
  }
  void step_s(double seconds) { steps(static_cast<int>(std::lround(seconds / T))); }

  /// boot → calibrating → standby.
  bool to_standby(int max_ticks = 1000) {
    for (int i = 0; i < max_ticks && out.mode != Mode::kStandby; ++i) step();
    return out.mode == Mode::kStandby;
  }
  /// ... → standby → assist (assist released, then pressed).
  bool to_assist(int max_ticks = 1000) {
    if (!to_standby(max_ticks)) return false;
    raw.op.assist = false;
    step();
    raw.op.assist = true;
    for (int i = 0; i < max_ticks && out.mode != Mode::kAssist; ++i) step();
    return out.mode == Mode::kAssist;
  }
  /// Assist with the ramp finished.
  bool to_full_assist() {
    if (!to_assist()) return false;
    step_s(cfg.ramp_time_s + 0.2);
    return out.mode == Mode::kAssist;
  }

  bool has_event(EventKind kind, std::uint64_t code) const {
    for (std::size_t i = 0; i < out.event_count; ++i) {
      if (out.events[i].kind == kind && out.events[i].code == code) return true;
    }
    return false;
  }
  const Event* find_event(EventKind kind, std::uint64_t code) const {
    for (std::size_t i = 0; i < out.event_count; ++i) {
      if (out.events[i].kind == kind && out.events[i].code == code) return &out.events[i];
    }
    return nullptr;
  }

  SafetyConfig cfg;
  double T;
  Supervisor sup;
  TickInput raw;
  SupervisorInput in;
  std::array<LegState, kSideCount> legs{};  ///< the legs as control leaves them
  SupervisorOutput out;
  std::int64_t now_ns = 1'000'000'000;
  std::uint64_t tick = 0;
  std::array<bool, kDeviceCount> stream{};
  std::array<bool, kDeviceCount> freeze{};
  std::array<std::int64_t, kDeviceCount> stamp_offset_ns{};
  std::array<std::uint16_t, kDeviceCount> seq{};
  std::array<std::uint16_t, kDeviceCount> seq_skip{};
  std::array<std::uint64_t, kDeviceCount> counter{};
  std::array<bool, kSideCount> drive_replies{true, true};
  bool drive_follows = true;
  int ticks_calibrating = 0;
};

inline std::uint64_t code(Fault f) { return static_cast<std::uint64_t>(f); }
inline std::uint64_t code(Limit l) { return static_cast<std::uint64_t>(l); }
inline std::uint64_t code(Mode from, Mode to) {
  return (static_cast<std::uint64_t>(from) << 8) | static_cast<std::uint64_t>(to);
}

}  // namespace hesa::safety::testing

// The supervisor's parameters: every number of SAFETY.md. Each is a required key of the device
// file (no silent default-filling for safety parameters); describe() is the one field list.
#pragma once

#include <cstdint>
#include <string>

#include "common/schema.hpp"

namespace hesa {

struct SafetyConfig {
  // Torque and motion (S1–S9)
  double torque_max_nm = 0.0;                     ///< S1
  double measured_torque_factor = 0.0;            ///< S2, × torque_max_nm
  std::int64_t measured_torque_ticks = 0;         ///< S2
  double torque_rate_max_nm_s = 0.0;              ///< S4
  double ramp_time_s = 0.0;                       ///< S5
  double flexion_soft_limit_deg = 0.0;            ///< S6
  double extension_soft_limit_deg = 0.0;          ///< S6 (a positive number of degrees)
  double range_of_motion_margin_deg = 0.0;        ///< S7
  double hip_speed_limit_deg_s = 0.0;             ///< S8
  double drive_temperature_derate_start_c = 0.0;  ///< S9 soft band start
  double drive_temperature_limit_c = 0.0;         ///< S9 hard limit
  double sign_check_torque_nm = 0.0;              ///< S10
  double sign_check_duration_s = 0.0;             ///< S10
  // Timing, watchdogs, stops (S11–S18)
  std::int64_t overrun_consecutive_limit = 0;  ///< S11
  double overrun_share_limit = 0.0;            ///< S11, share of ticks in 1 s
  double stream_timeout_s = 0.0;               ///< S12
  double operator_link_timeout_s = 0.0;        ///< S18
  // Sensors (S19–S27)
  double timestamp_jump_limit_s = 0.0;        ///< S19
  std::int64_t lost_samples_burst_limit = 0;  ///< S20
  std::int64_t stuck_samples_limit = 0;       ///< S21
  double saturation_share_limit = 0.0;        ///< S22, share of the last second
  double chip_disagreement_accel_m_s2 = 0.0;  ///< S23
  double chip_disagreement_gyro_deg_s = 0.0;  ///< S23
  double chip_disagreement_time_s = 0.0;      ///< S23
  double quaternion_norm_error_limit = 0.0;   ///< S24
  double phase_confidence_min = 0.0;          ///< S26, walking confidence needed to assist
  double stride_period_ratio_min = 0.0;       ///< S26
  double stride_period_ratio_max = 0.0;       ///< S26
  double trunk_rate_limit_deg_s = 0.0;        ///< S27
  double trunk_tilt_limit_deg = 0.0;          ///< S27
  // Communication (S29)
  std::int64_t rejected_frames_limit_per_s = 0;  ///< S29, rejected CAN frames within 1 s
};

/// Adds the `safety` keys, all required (SAFETY.md gives their defaults as the values of the
/// shipped config/hesa.yaml, not as schema defaults).
void describe(schema::Section& safety, SafetyConfig& config);

/// Checks every key against the ranges and orderings of describe() (the same field list the
/// loader uses). Returns "" when valid, else one line naming the key, its value and the range.
/// Not rt-safe (builds the schema); called once when the supervisor is constructed.
std::string validate(const SafetyConfig& config);

}  // namespace hesa

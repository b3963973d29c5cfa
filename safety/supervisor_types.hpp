// What the safety supervisor reads and writes every tick (SAFETY.md is its contract).
//
// The supervisor reads the raw TickInput itself (device batches, actuator feedback, operator
// command, bus state, overrun flag), the tick's LegStates (common/tick.hpp: what estimation,
// phase and control found and asked for per leg) and a SupervisorInput with the per-device and
// trunk figures of estimation. Split of the work:
//
//   computed by the supervisor from the raw TickInput (independent of estimation):
//     S11 overrun counting and share, S12 stream age of every IMU and drive, S19 timestamp
//     monotonicity and jumps, S20 sequence gaps, S21 stuck raw values, S2 measured over-torque,
//     S9 drive temperature, S16 e-stop, S18 link-loss timer, S28 bus state, S29 rejected-frame
//     rate, S30 drive fault / EMCY code.
//   handed over by estimation (it knows the mounting and the full scale):
//     S22 how many samples of this tick had a channel at full scale (the supervisor keeps the
//     1 s share), S23 chip-1/chip-2 disagreement magnitudes after mounting compensation (the
//     supervisor keeps the sustain timer), S24 the orientation quaternion and the estimator's
//     own gravity-plausibility flag (the supervisor checks finiteness and the norm), hip angles
//     and velocities, S26 walking flag, confidence and stride periods, S27 trunk rate and tilt,
//     calibration done, S10 sign-check result.
//   handed over by control (in the LegStates): the desired torque per side, and the sign-check
//     torque request.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/body.hpp"
#include "common/fault.hpp"
#include "common/mode.hpp"
#include "common/tick.hpp"

namespace hesa::safety {

/// Per-device figures from estimation for this tick.
struct DeviceHealth {
  bool present = false;  ///< the device is configured (an absent device is never checked)
  /// S22: samples of this tick's batch with any channel at full scale (either chip).
  std::uint16_t saturated_samples = 0;
  /// S23: largest chip-1/chip-2 disagreement of this tick after mounting compensation;
  /// 0 for a single-chip device. Non-finite counts as a disagreement.
  double chip_disagreement_accel_m_s2 = 0.0;
  double chip_disagreement_gyro_rad_s = 0.0;
  /// S24: the orientation filter's state once it is initialised.
  bool orientation_initialised = false;
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};  ///< sensor_to_world
  bool orientation_plausible = true;  ///< estimator's gravity-consistency check passed
};

struct SupervisorInput {
  std::uint64_t tick = 0;  ///< tick index, copied into events
  std::array<DeviceHealth, kDeviceCount> devices{};
  bool calibration_done = false;  ///< standing calibration finished (see Supervisor)
  bool trunk_valid = false;       ///< S27 figures below are meaningful
  double trunk_rate_rad_s = 0.0;  ///< norm of the torso angular rate
  double trunk_tilt_rad = 0.0;    ///< torso tilt from the calibrated upright
};

/// S25: the named pre-assist checks. A failing check is a set bit in PreAssistFailures.
enum class PreAssistCheck : std::uint32_t {
  kConfigValid = 1u << 0,        ///< SafetyConfig and T passed validate()
  kNoFault = 1u << 1,            ///< nothing latched and no fault condition present
  kDevicesFresh = 1u << 2,       ///< every present IMU and drive delivered within the timeout
  kDevicesConsistent = 1u << 3,  ///< no chip disagreement, saturation or invalid orientation
  kCalibrationDone = 1u << 4,
  kDrivesEnabled = 1u << 5,    ///< every present drive reports enabled
  kDrivesNoFault = 1u << 6,    ///< no drive fault, bus not passive/off
  kSignCheckPassed = 1u << 7,  ///< S10 passed on every present joint
  kAnglesValid = 1u << 8,      ///< hip angles valid on every present side
  kOperatorLink = 1u << 9,     ///< the operator link is alive
  kTrunkUpright = 1u << 10,    ///< S27 figures valid and within limits
};
inline constexpr std::size_t kPreAssistCheckCount = 11;
inline constexpr std::array<std::string_view, kPreAssistCheckCount> kPreAssistCheckNames = {
    "config_valid",     "no_fault",       "devices_fresh",   "devices_consistent",
    "calibration_done", "drives_enabled", "drives_no_fault", "sign_check_passed",
    "angles_valid",     "operator_link",  "trunk_upright"};
using PreAssistFailures = BitSet<PreAssistCheck>;

constexpr std::string_view pre_assist_check_name(PreAssistCheck c) noexcept {
  const auto bits = static_cast<std::uint32_t>(c);
  if (bits == 0 || std::popcount(bits) != 1) return {};
  const auto i = static_cast<std::size_t>(std::countr_zero(bits));
  return i < kPreAssistCheckCount ? kPreAssistCheckNames[i] : std::string_view{};
}

/// Upper bound of events one tick can produce: one per fault bit (logged when it latches),
/// one per (side, limit) and per global limit rising edge, one mode change and one refusal per
/// operator request kind. The buffer holds them all: safety events are never decimated (S31).
inline constexpr std::size_t kMaxSupervisorEvents =
    kFaultBitCount + (kSideCount + 1) * kLimitBitCount + kDeviceCount + 1 + 3;

struct SupervisorOutput {
  std::array<double, kSideCount> torque_command_nm{};  ///< what may be sent (S1–S9)
  bool drives_enabled = false;  ///< false in boot, calibrating and fault (S13)
  Mode mode = Mode::kBoot;
  FaultSet faults;      ///< latched faults
  FaultSet conditions;  ///< fault conditions present this tick (reset needs none)
  LimitSet limits;      ///< union of every limit active this tick
  std::array<LimitSet, kSideCount> side_limits{};
  PreAssistFailures pre_assist_failures;  ///< S25, evaluated every tick
  std::array<Event, kMaxSupervisorEvents> events{};
  std::uint8_t event_count = 0;
};

}  // namespace hesa::safety

// The per-side torque limiter: the last numbers a torque passes before the command stage.
// Pure, rt-safe. Two calls per side and tick, so that a fault found by check() is latched by
// the supervisor before shape() runs and the same tick commands zero (S13):
//
//   check(): S3 non-finite desired torque, S7 range-of-motion overshoot, S9 hard temperature,
//            S2 measured over-torque for N consecutive ticks.
//   shape(): in this order
//     fault reaction → exactly 0, immediately (S13/S16; the rate limit does not apply)
//     S6 ROM soft limit: torque that would move the hip further out is removed (immediately)
//     S8 speed limit: torque in the direction of motion is removed (immediately)
//     S9 temperature derate: linear to zero across [derate_start, limit]
//     S1 magnitude clamp to torque_max (or the sign-check torque in standby)
//     S5/S18/S26 scale: ramp-in, link-loss ramp-down, gait gate (from the supervisor)
//     S4 rate limit toward that target
//     and finally the result is clamped into [min(0, d), max(0, d)] with d the clamped desired
//     torque: the output is never larger than, nor of opposite sign to, what was asked for.
//
// S4 applies to assistance: any growth of abs(τ), and any decrease the desired torque allows.
// A decrease faster than the rate limit happens only toward zero and only for a named reason:
// the fault reaction, S6/S8 removal, or the desired torque itself dropping faster.
#pragma once

#include <array>
#include <cstdint>

#include "common/fault.hpp"
#include "common/tick.hpp"
#include "safety/safety_config.hpp"

namespace hesa::safety {

/// One side as the limiter sees it: the leg's hip angle and velocity, its drive's feedback and
/// the torque asked for (the strategy's, or the sign check's in standby).
struct LimiterInput {
  const LegState& leg;
  const ActuatorFeedback& drive;
  double desired_nm = 0.0;
};

/// Set by the supervisor for this tick.
struct LimiterSettings {
  bool zero = false;              ///< fault reaction or a mode without torque: 0 now
  double magnitude_max_nm = 0.0;  ///< torque_max_nm, or the sign-check torque in standby
  double scale = 0.0;             ///< [0, 1]: ramp × link-loss × gait gate
};

struct LimiterState {
  double previous_command_nm = 0.0;
  std::int64_t over_torque_ticks = 0;  ///< S2 consecutive ticks above the threshold
};

struct LimiterChecks {
  bool non_finite = false;  ///< S3 (desired, angle or velocity non-finite)
  double non_finite_value = 0.0;
  bool range_of_motion = false;  ///< S7 overshoot beyond soft limit + margin
  double range_of_motion_rad = 0.0;
  double range_of_motion_limit_rad = 0.0;
  bool over_temperature = false;  ///< S9 hard limit (non-finite temperature included)
  double temperature_c = 0.0;
  bool over_torque = false;  ///< S2
  double measured_torque_nm = 0.0;
};

struct LimiterResult {
  double command_nm = 0.0;
  LimitSet limits;
  /// Per Limit bit index: the value that triggered it and the threshold it met (S31).
  std::array<double, kLimitBitCount> value{};
  std::array<double, kLimitBitCount> threshold{};
};

class Limiter {
 public:
  Limiter() = default;
  Limiter(const SafetyConfig& config, double period_s) noexcept;

  void check(const LimiterInput& in, LimiterState& state, LimiterChecks& checks) const noexcept;
  void shape(const LimiterInput& in, const LimiterSettings& settings, LimiterState& state,
             LimiterResult& result) const noexcept;

  double torque_max_nm() const noexcept { return torque_max_nm_; }
  double max_step_nm() const noexcept { return max_step_nm_; }  ///< rate limit × T

 private:
  double torque_max_nm_ = 0.0;
  double over_torque_nm_ = 0.0;
  std::int64_t over_torque_ticks_ = 1;
  double max_step_nm_ = 0.0;
  double rate_max_nm_s_ = 0.0;
  double flexion_limit_rad_ = 0.0;
  double extension_limit_rad_ = 0.0;  ///< positive
  double margin_rad_ = 0.0;
  double speed_limit_rad_s_ = 0.0;
  double derate_start_c_ = 0.0;
  double temperature_limit_c_ = 0.0;
};

}  // namespace hesa::safety

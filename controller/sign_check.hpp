// S10: before assist is first enabled, per joint: a small torque must move the joint, or read
// back as torque, in the same direction. Runs in standby once the calibration is done: asks
// the supervisor for +τ_check for the configured duration (the supervisor clamps and limits it
// like any torque), then checks the drive's measured torque (or velocity) sign.
#pragma once

#include <array>
#include <cstdint>

#include "common/body.hpp"
#include "common/tick.hpp"

namespace hesa::controller {

struct SignCheckState {
  enum class Phase : std::uint8_t { kIdle, kRunning, kPassed, kFailed };
  std::array<Phase, kSideCount> phase{};
  std::array<double, kSideCount> elapsed_s{};
  std::array<double, kSideCount> torque_sum_nm{};
  std::array<double, kSideCount> velocity_sum_rad_s{};
  std::array<int, kSideCount> samples{};
};

class SignCheck {
 public:
  SignCheck(double torque_nm, double duration_s) noexcept
      : torque_nm_(torque_nm), duration_s_(duration_s) {}

  /// rt-safe. `run`: the mode is standby with calibration done. Returns the torque to request
  /// per side in `request_nm` (0 when not running).
  void step(bool run, const std::array<ActuatorFeedback, kSideCount>& feedback, double dt_s,
            std::array<double, kSideCount>& request_nm) noexcept;
  /// Restart from scratch (after a fault reset or a new calibration).
  void reset() noexcept { state_ = SignCheckState{}; }
  bool passed(Side side) const noexcept {
    return state_.phase[index(side)] == SignCheckState::Phase::kPassed;
  }
  bool failed(Side side) const noexcept {
    return state_.phase[index(side)] == SignCheckState::Phase::kFailed;
  }
  const SignCheckState& state() const noexcept { return state_; }

 private:
  double torque_nm_;
  double duration_s_;
  SignCheckState state_;
};

}  // namespace hesa::controller

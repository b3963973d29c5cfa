#include "controller/sign_check.hpp"

#include <cmath>

namespace hesa::controller {

void SignCheck::step(bool run, const std::array<ActuatorFeedback, kSideCount>& feedback,
                     double dt_s, std::array<double, kSideCount>& request_nm) noexcept {
  using Phase = SignCheckState::Phase;
  for (std::size_t i = 0; i < kSideCount; ++i) {
    request_nm[i] = 0.0;
    auto& phase = state_.phase[i];
    const auto& fb = feedback[i];
    if (!fb.present) {
      phase = Phase::kPassed;  // no drive on this side: nothing can push the wrong way
      continue;
    }
    if (phase == Phase::kPassed || phase == Phase::kFailed) continue;
    if (!run || !fb.enabled || fb.drive_fault) {
      if (phase == Phase::kRunning) phase = Phase::kIdle;  // interrupted: start over
      continue;
    }
    if (phase == Phase::kIdle) {
      phase = Phase::kRunning;
      state_.elapsed_s[i] = 0.0;
      state_.torque_sum_nm[i] = 0.0;
      state_.velocity_sum_rad_s[i] = 0.0;
      state_.samples[i] = 0;
    }
    request_nm[i] = torque_nm_;
    state_.elapsed_s[i] += dt_s;
    // Judge on the second half of the window, after the drive's torque has risen.
    if (state_.elapsed_s[i] > 0.5 * duration_s_ && fb.fresh) {
      state_.torque_sum_nm[i] += fb.torque_nm;
      state_.velocity_sum_rad_s[i] += fb.velocity_rad_s;
      ++state_.samples[i];
    }
    if (state_.elapsed_s[i] >= duration_s_) {
      request_nm[i] = 0.0;
      const int n = state_.samples[i];
      const double mean_torque = n > 0 ? state_.torque_sum_nm[i] / n : 0.0;
      const double mean_velocity = n > 0 ? state_.velocity_sum_rad_s[i] / n : 0.0;
      // The reply must agree in sign with the request: read-back torque above a quarter of
      // the request, or the joint moving the requested way; opposite signs fail.
      const bool torque_ok = mean_torque > 0.25 * torque_nm_;
      const bool moved_ok = mean_velocity > 1e-3 && !(mean_torque < -0.25 * torque_nm_);
      phase = (n > 0 && (torque_ok || moved_ok)) ? Phase::kPassed : Phase::kFailed;
    }
  }
}

}  // namespace hesa::controller

// Physics of a simulated hip drive between the drive emulator's commanded torque and the torque
// the wearer feels: a first-order torque bandwidth, saturation at the model's peak torque, and a
// first-order thermal model (copper losses ∝ τ², cooling to ambient) whose temperature the
// emulator reports (S9 is tested against it).
#pragma once

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hesa::sim {

struct DriveDynamicsConfig {
  double torque_bandwidth_hz = 40.0;      ///< closed current loop + compliance, −3 dB
  double torque_limit_nm = 18.0;          ///< joint-side saturation (AK80-9 peak)
  double ambient_temperature_c = 30.0;
  double thermal_time_constant_s = 300.0; ///< winding to ambient
  double heating_c_per_nm2 = 0.12;        ///< steady-state rise per Nm² of continuous torque
};

struct DriveDynamicsState {
  double torque_nm = 0.0;
  double temperature_c = 30.0;
};

class DriveDynamics {
 public:
  explicit DriveDynamics(const DriveDynamicsConfig& c) noexcept : config_(c) {
    state_.temperature_c = c.ambient_temperature_c;
  }
  /// rt-safe. Advances by dt toward the commanded torque; returns the applied torque.
  double step(double commanded_nm, double dt_s) noexcept {
    const double target = std::isfinite(commanded_nm)
                              ? std::clamp(commanded_nm, -config_.torque_limit_nm,
                                           config_.torque_limit_nm)
                              : 0.0;
    const double a = 1.0 - std::exp(-2.0 * kPi * config_.torque_bandwidth_hz * dt_s);
    state_.torque_nm += a * (target - state_.torque_nm);
    const double steady = config_.ambient_temperature_c +
                          config_.heating_c_per_nm2 * state_.torque_nm * state_.torque_nm;
    const double b = 1.0 - std::exp(-dt_s / config_.thermal_time_constant_s);
    state_.temperature_c += b * (steady - state_.temperature_c);
    return state_.torque_nm;
  }
  const DriveDynamicsState& state() const noexcept { return state_; }
  void set_temperature_c(double t) noexcept { state_.temperature_c = t; }

 private:
  DriveDynamicsConfig config_;
  DriveDynamicsState state_;
};

}  // namespace hesa::sim

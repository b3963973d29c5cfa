#include "estimation/interim_orientation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hesa::estimation {

void describe(schema::Section& s, InterimOrientationFilterConfig& c) {
  s.real("accel_time_constant_s", c.accel_time_constant_s, 0.01, 100.0,
         "time constant of the gravity correction", 1.0);
  s.real("accel_trust_band_m_s2", c.accel_trust_band_m_s2, 0.1, 20.0,
         "gravity correction weight falls linearly to 0 at this distance from 1 g", 2.0);
  s.real("gravity_m_s2", c.gravity_m_s2, 9.7, 9.9, "local gravity", 9.80665);
}

InterimOrientationFilter::InterimOrientationFilter(const InterimOrientationFilterConfig& c)
    : config_(c) {
  if (!(c.accel_time_constant_s > 0.0) || !(c.accel_trust_band_m_s2 > 0.0)) {
    throw std::invalid_argument(
        "orientation.accel_time_constant_s and accel_trust_band_m_s2 must be > 0");
  }
  gain_per_s_ = 1.0 / c.accel_time_constant_s;
}

// rt-safe
void InterimOrientationFilter::update(const Vec3& gyro, const Vec3& accel, double dt) noexcept {
  if (!gyro.allFinite() || !accel.allFinite() || !std::isfinite(dt) || dt <= 0.0) return;
  const double an = accel.norm();
  if (!state_.initialised) {
    if (an < 0.5 * config_.gravity_m_s2) return;  // no usable gravity yet
    state_.sensor_to_world = Quat::FromTwoVectors(accel / an, Vec3::UnitZ());
    state_.initialised = true;
    return;
  }
  Vec3 omega = gyro;
  if (an > 1e-6) {
    const double weight =
        std::clamp(1.0 - std::abs(an - config_.gravity_m_s2) / config_.accel_trust_band_m_s2,
                   0.0, 1.0);
    const Vec3 up_estimated = state_.sensor_to_world.conjugate() * Vec3::UnitZ();
    omega += (gain_per_s_ * weight) * (accel / an).cross(up_estimated);
  }
  const Vec3 half = 0.5 * dt * omega;
  const double angle = half.norm();
  Quat dq;
  if (angle > 1e-12) {
    const Vec3 axis = half / angle;
    dq = Quat(std::cos(angle), std::sin(angle) * axis.x(), std::sin(angle) * axis.y(),
              std::sin(angle) * axis.z());
  } else {
    dq = Quat(1.0, half.x(), half.y(), half.z());
  }
  state_.sensor_to_world = (state_.sensor_to_world * dq).normalized();
}

}  // namespace hesa::estimation

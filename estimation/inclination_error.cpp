#include "estimation/inclination_error.hpp"

#include <cmath>
#include <limits>

#include "common/units.hpp"

namespace hesa::estimation {

double inclination_error_rad(const Quat& estimate_sensor_to_world,
                             const Quat& truth_sensor_to_world) noexcept {
  const double ne = estimate_sensor_to_world.norm();
  const double nt = truth_sensor_to_world.norm();
  if (!std::isfinite(ne) || !std::isfinite(nt) || ne <= 0.0 || nt <= 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Quat e =
      truth_sensor_to_world.normalized() * estimate_sensor_to_world.normalized().conjugate();
  // e = (w, x, y, z) = heading(z) ⊗ tilt: the tilt angle θ has cos θ = 1 − 2(x² + y²), i.e.
  // sin(θ/2) = √(x² + y²), cos(θ/2) = √(w² + z²); atan2 keeps it accurate near 0.
  const double horizontal = std::sqrt(e.x() * e.x() + e.y() * e.y());
  const double vertical = std::sqrt(e.w() * e.w() + e.z() * e.z());
  return 2.0 * std::atan2(horizontal, vertical);
}

bool InclinationScore::add(const Quat& estimate_sensor_to_world, const Quat& truth_sensor_to_world,
                           bool scored) noexcept {
  if (!scored) return false;
  const double e = inclination_error_rad(estimate_sensor_to_world, truth_sensor_to_world);
  if (!std::isfinite(e)) return false;
  ++count_;
  sum_sq_rad2_ += e * e;
  if (e > max_rad_) max_rad_ = e;
  return true;
}

double InclinationScore::rms_deg() const noexcept {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return rad_to_deg(std::sqrt(sum_sq_rad2_ / static_cast<double>(count_)));
}

double InclinationScore::max_deg() const noexcept {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return rad_to_deg(max_rad_);
}

}  // namespace hesa::estimation

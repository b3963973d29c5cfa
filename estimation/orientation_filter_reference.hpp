// The orientation filter written plainly: docs/orientation-filter.md's equations one to one, in
// Eigen, with no performance tricks. OrientationFilter (orientation_filter.hpp) is the fast
// version used on the control path; a test requires both to give the same quaternions to 1e-12
// on recorded and generated motion. Not rt-safe by contract (it does not allocate either, but
// nobody measured it); for tests, tools and readers.
#pragma once

#include "estimation/orientation_filter.hpp"

namespace hesa::estimation {

class OrientationFilterReference {
 public:
  /// Throws std::invalid_argument on an invalid config (see validate()).
  explicit OrientationFilterReference(const OrientationFilterConfig& config);

  /// Same contract as OrientationFilter::update().
  void update(const Vec3& gyro_rad_s, const Vec3& accel_m_s2, double dt_s) noexcept;

  const OrientationFilterState& state() const noexcept { return state_; }
  void set_state(const OrientationFilterState& state) noexcept { state_ = state; }
  /// Same as OrientationFilter::set_gyro_bias().
  void set_gyro_bias(const Vec3& bias_rad_s) noexcept;

 private:
  OrientationFilterConfig config_;
  OrientationFilterState state_;
};

}  // namespace hesa::estimation

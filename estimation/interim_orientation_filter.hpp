// A small quaternion complementary filter (thesis 2.3.1–2.3.2, Mahony-style proportional
// gravity correction) that the device pipeline uses until the orientation engineer's
// estimation::OrientationFilter is on main. Same interface shape, so swapping it is one alias in
// estimation/device_orientation.hpp.
#pragma once

#include "common/math_types.hpp"
#include "common/schema.hpp"

namespace hesa::estimation {

struct InterimOrientationFilterConfig {
  double accel_time_constant_s = 1.0;   ///< time constant of the gravity correction
  double accel_trust_band_m_s2 = 2.0;   ///< correction weight falls to 0 at |‖a‖ − g| = this
  double gravity_m_s2 = 9.80665;
};

void describe(schema::Section& section, InterimOrientationFilterConfig& config);

struct InterimOrientationFilterState {
  Quat sensor_to_world = Quat::Identity();  ///< world z up, heading arbitrary
  bool initialised = false;
};

class InterimOrientationFilter {
 public:
  explicit InterimOrientationFilter(const InterimOrientationFilterConfig& config);
  /// rt-safe. The first finite sample initialises the tilt from gravity (heading 0).
  void update(const Vec3& gyro_rad_s, const Vec3& accel_m_s2, double dt_s) noexcept;
  const InterimOrientationFilterState& state() const noexcept { return state_; }
  void set_state(const InterimOrientationFilterState& s) noexcept { state_ = s; }
  void reset() noexcept { state_ = {}; }

 private:
  InterimOrientationFilterConfig config_;
  double gain_per_s_ = 1.0;
  InterimOrientationFilterState state_;
};

}  // namespace hesa::estimation

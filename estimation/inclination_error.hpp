// The inclination error of an orientation estimate against a reference (../shared/data/README.md,
// BROAD): the error rotation expressed in the world frame, its part about the vertical removed,
// the angle of the rest. Both orientations are sensor→world with world z up; their world
// headings may differ (a gyro+accel filter's heading is arbitrary), the score does not see it.
#pragma once

#include <cstddef>

#include "common/math_types.hpp"

namespace hesa::estimation {

/// Inclination error (rad, in [0, π]) of `estimate_sensor_to_world` against
/// `truth_sensor_to_world`. With q_e = q_truth ⊗ q_estimate⁻¹ (world-frame error) split as
/// q_e = q_heading(about z) ⊗ q_tilt, it is the angle of q_tilt, which equals the angle between
/// the two "up in sensor" vectors. Returns NaN if either quaternion is not finite or is zero.
double inclination_error_rad(const Quat& estimate_sensor_to_world,
                             const Quat& truth_sensor_to_world) noexcept;

/// Accumulates the RMS inclination error over the scored samples.
class InclinationScore {
 public:
  /// Adds one sample if `scored` and both quaternions are finite; returns whether it counted.
  bool add(const Quat& estimate_sensor_to_world, const Quat& truth_sensor_to_world,
           bool scored = true) noexcept;
  std::size_t count() const noexcept { return count_; }
  /// RMS in degrees (NaN when nothing was scored).
  double rms_deg() const noexcept;
  /// Largest single error, degrees (NaN when nothing was scored).
  double max_deg() const noexcept;

 private:
  std::size_t count_ = 0;
  double sum_sq_rad2_ = 0.0;
  double max_rad_ = 0.0;
};

}  // namespace hesa::estimation

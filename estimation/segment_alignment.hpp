// Sensor-to-segment alignment (thesis 3.1.2) of one device.
//
// Segment axes (REFERENCE.md §1, ISB): x anterior, y superior, z to the wearer's right.
// - vertical (y): standing still, the segment's superior axis is the gravity direction in the
//   sensor, G = R·B (eq. 3.9) solved in least squares = the normalised mean specific force; in
//   the walking-only mode it is the mean "up" of the orientation filter over the learning window.
// - flexion axis (z, thighs): the dominant rotation axis of the thigh while walking = principal
//   eigenvector of the gyro second moment Σ ω ωᵀ, projected perpendicular to the vertical. Its
//   sign is chosen so that the flexion rate ω·z has positive skewness: the swing (flexion) is
//   faster than the stance extension in gait, for either side, and that needs no standing pose.
// - heading of a segment without a learnt axis (the torso): the nominal mounting's anterior axis
//   projected perpendicular to the vertical (or, when that is nearly vertical, the sensor axis
//   most perpendicular to it). Its residual error is about the vertical and is absorbed by the
//   hip heading offset (HipKinematics) while the torso is upright.
#pragma once

#include "common/math_types.hpp"
#include "common/schema.hpp"

namespace hesa::estimation {

struct SegmentAlignmentConfig {
  /// Nominal segment → sensor mounting, intrinsic rotations about x, y, z in degrees
  /// (formats §4: identity).
  schema::Triple nominal_rotation_xyz_deg{0.0, 0.0, 0.0};
  bool learn_flexion_axis = true;        ///< thighs: true; torso: false
  double learning_motion_s = 8.0;        ///< moving time (|ω| above threshold) to learn from
  double motion_threshold_rad_s = 0.5;
  double min_axis_share = 0.6;           ///< principal eigenvalue / trace needed to accept
};

void describe(schema::Section& section, SegmentAlignmentConfig& config);

struct SegmentAlignmentState {
  Quat segment_to_sensor = Quat::Identity();
  bool vertical_known = false;
  bool flexion_axis_known = false;
  Vec3 vertical_in_sensor = Vec3::UnitY();
  Vec3 flexion_axis_in_sensor = Vec3::UnitZ();
  // Learning accumulators.
  Mat3 gyro_moment2 = Mat3::Zero();
  double gyro_moment3[3][3][3] = {};
  Vec3 up_sum = Vec3::Zero();
  double up_count = 0.0;
  double up_time_s = 0.0;
  double motion_time_s = 0.0;
  double axis_share = 0.0;  ///< principal eigenvalue share of the last solve
};

class SegmentAlignment {
 public:
  explicit SegmentAlignment(const SegmentAlignmentConfig& config);

  /// Standing: sets the vertical from the mean specific force (device axes); keeps a learnt
  /// flexion axis only if it is still nearly perpendicular. rt-safe.
  void set_vertical(const Vec3& gravity_in_sensor) noexcept;
  /// Restarts learning (keeps the vertical). rt-safe.
  void begin_learning() noexcept;
  /// rt-safe. Accumulates one walking sample: gyro in sensor axes and the orientation
  /// filter's up direction in sensor axes (used when learn_vertical is true). Returns true on
  /// the tick the learning completed.
  bool update_walking(const Vec3& gyro_rad_s, const Vec3& up_in_sensor, double dt_s,
                      bool learn_vertical) noexcept;
  bool learning_complete() const noexcept;

  const SegmentAlignmentState& state() const noexcept { return state_; }
  void set_state(const SegmentAlignmentState& s) noexcept { state_ = s; }
  const Quat& segment_to_sensor() const noexcept { return state_.segment_to_sensor; }

 private:
  void rebuild() noexcept;
  SegmentAlignmentConfig config_;
  Mat3 nominal_ = Mat3::Identity();  ///< segment → sensor
  SegmentAlignmentState state_;
};

}  // namespace hesa::estimation

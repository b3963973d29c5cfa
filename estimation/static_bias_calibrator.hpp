// Static bias per chip and axis (thesis 2.1.3), least squares over still periods.
//
// Gyroscope: the bias is the mean rate (the earth's rate, 7e-5 rad/s, is below the noise).
// Accelerometer: the mean specific force of a still pose is m = Rᵀ·g·up + b with the pose R
// unknown and only ‖g‖ known. From ONE pose only the bias component along gravity is observable:
// b∥ = (‖m‖ − g)·m/‖m‖ (the perpendicular part is indistinguishable from a tilt, and the segment
// alignment absorbs it). From several well-spread poses the full bias is the centre of the
// sphere of radius g through the pose means: min_b Σ(‖m_i − b‖ − g)², solved by Gauss–Newton.
#pragma once

#include <array>
#include <cstddef>

#include "common/schema.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

struct StaticBiasConfig {
  double min_duration_s = 2.0;   ///< still time per pose needed to accept it
  double gravity_m_s2 = 9.80665;
};

void describe(schema::Section& section, StaticBiasConfig& config);

struct ChipBias {
  Vec3 accel_m_s2 = Vec3::Zero();
  Vec3 gyro_rad_s = Vec3::Zero();
};

enum class AccelBiasMethod : std::uint8_t {
  kNone,          ///< no pose
  kAlongGravity,  ///< one pose (or poorly spread poses): only the gravity-parallel part
  kSphereFit,     ///< ≥ 4 spread poses: full 3-axis bias
};

struct StaticBiasResult {
  bool valid = false;
  ChipBias bias;
  AccelBiasMethod accel_method = AccelBiasMethod::kNone;
  Vec3 gravity_direction_in_sensor = Vec3::UnitZ();  ///< "up" of the last pose (unit)
  std::size_t pose_count = 0;
  double accel_residual_m_s2 = 0.0;  ///< rms of ‖m_i − b‖ − g
};

class StaticBiasCalibrator {
 public:
  static constexpr std::size_t kMaxPoses = 12;
  explicit StaticBiasCalibrator(const StaticBiasConfig& config);

  /// rt-safe. One still sample of the current pose (already thermally compensated).
  void add(const ImuSi& sample, double dt_s) noexcept;
  /// rt-safe. Closes the current pose; false (pose discarded) if it was shorter than
  /// min_duration_s or the pose table is full.
  bool finish_pose() noexcept;
  /// rt-safe. Discards the current (unfinished) pose, e.g. when the wearer moved.
  void discard_pose() noexcept;
  void reset() noexcept;
  double current_duration_s() const noexcept { return duration_s_; }
  std::size_t pose_count() const noexcept { return pose_count_; }

  /// rt-safe (fixed iterations, fixed-size arrays).
  StaticBiasResult solve() const noexcept;

 private:
  StaticBiasConfig config_;
  Vec3 accel_sum_ = Vec3::Zero();
  Vec3 gyro_sum_ = Vec3::Zero();
  double count_ = 0.0;
  double duration_s_ = 0.0;
  std::array<Vec3, kMaxPoses> accel_means_{};
  std::array<Vec3, kMaxPoses> gyro_means_{};
  std::array<double, kMaxPoses> weights_{};
  std::size_t pose_count_ = 0;
};

}  // namespace hesa::estimation

// The thesis's signal conditioning (2.3.3), each stage switchable: accelerometer low-pass,
// gyroscope band limiting, and a threshold filter on the residual gyro noise.
//
// Band limiting of the gyro is a low-pass at the upper band edge only: a lower (high-pass) edge
// would remove the constant rate of a turn that the orientation filter integrates; the
// low-frequency error is the bias, removed by calibration instead. The biquads assume the nominal
// sample rate.
#pragma once

#include <array>
#include <cmath>

#include "common/schema.hpp"
#include "estimation/biquad.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

struct ImuFiltersConfig {
  double sample_rate_hz = 200.0;  ///< nominal device rate the coefficients are designed for
  bool accel_lowpass_enabled = true;
  double accel_cutoff_hz = 20.0;
  bool gyro_lowpass_enabled = true;
  double gyro_cutoff_hz = 40.0;
  bool gyro_threshold_enabled = false;   ///< thesis: removes residual noise, costs slow motion
  double gyro_threshold_rad_s = 0.0087;  ///< |ω_i| below this is set to 0 (0.5 °/s)
};

void describe(schema::Section& section, ImuFiltersConfig& config);

class ImuFilters {
 public:
  /// Designs the sections (throws std::invalid_argument for a cut-off at or above Nyquist).
  explicit ImuFilters(const ImuFiltersConfig& config);
  /// rt-safe. Filters x in place. The first call primes the filters with x (no start transient).
  /// Inline: it runs for every device sample on the control thread.
  [[gnu::always_inline]] void update(ImuSi& x) noexcept;
  void reset() noexcept { primed_ = false; }

 private:
  /// The same section on the three axes of a vector (Biquad's arithmetic, per component).
  struct AxisBiquads {
    BiquadCoefficients c;
    Vec3 z1 = Vec3::Zero();
    Vec3 z2 = Vec3::Zero();
    Vec3 step(const Vec3& x) noexcept {  // rt-safe
      Vec3 y = c.b0 * x + z1;
      z1 = c.b1 * x - c.a1 * y + z2;
      z2 = c.b2 * x - c.a2 * y;
      return y;
    }
    void prime(const Vec3& x) noexcept {  // rt-safe; Biquad::prime per component
      const double dc = (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
      const Vec3 y = dc * x;
      z2 = c.b2 * x - c.a2 * y;
      z1 = y - c.b0 * x;
    }
  };

  ImuFiltersConfig config_;
  AxisBiquads accel_{};
  AxisBiquads gyro_{};
  bool primed_ = false;
};

// rt-safe
inline void ImuFilters::update(ImuSi& x) noexcept {
  if (!primed_) {
    accel_.prime(x.accel_m_s2);
    gyro_.prime(x.gyro_rad_s);
    primed_ = true;
  }
  if (config_.accel_lowpass_enabled) x.accel_m_s2 = accel_.step(x.accel_m_s2);
  if (config_.gyro_lowpass_enabled) x.gyro_rad_s = gyro_.step(x.gyro_rad_s);
  if (config_.gyro_threshold_enabled) {
    for (Eigen::Index i = 0; i < 3; ++i) {
      if (std::abs(x.gyro_rad_s[i]) < config_.gyro_threshold_rad_s) x.gyro_rad_s[i] = 0.0;
    }
  }
}

}  // namespace hesa::estimation

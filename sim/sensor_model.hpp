// The simulated yIMU: mounting of chip 1 on the segment, chip 2 opposed to chip 1, and each
// chip's register values with the thesis's error model (Shetty 2016, ch. 2; REFERENCE.md §3):
// white noise (Table 2.9), static bias, first-order Markov drifting bias (Table 2.11),
// temperature slopes (Table 2.2) over a warming device temperature, saturation at full scale,
// quantisation to int16, timestamp jitter and lost samples (sequence gaps).
//
// A share `common_mode_share` of the white noise, of the Markov drift, of the static bias and of
// the temperature slope is common to both chips *in their own axes* (thesis 2.2: the same
// physical effect on two identical chips). On the axes where chip 2 opposes chip 1 (y and z with
// the default 180° about x), the fused (chip1 + M·chip2)/2 cancels that share; on x it adds.
#pragma once

#include <array>
#include <cstdint>

#include "common/imu_sample.hpp"
#include "common/math_types.hpp"
#include "sim/random.hpp"
#include "sim/wearer.hpp"

namespace hesa::sim {

using Axes3 = std::array<double, 3>;

/// One chip's error parameters, in the thesis's units (per chip axis x, y, z).
struct ChipErrorConfig {
  Axes3 accel_noise_variance_m2_s4 = {0.0357, 0.0361, 0.0177};  ///< Table 2.9
  Axes3 gyro_noise_variance_dps2 = {0.0500, 0.0625, 0.0261};    ///< Table 2.9, (°/s)²
  Axes3 accel_markov_phi = {0.9987, 0.9976, 0.9998};            ///< Table 2.11
  Axes3 accel_markov_sigma2_m2_s4 = {7.8813e-7, 7.9789e-7, 3.7878e-7};
  Axes3 gyro_markov_phi = {0.9970, 0.9980, 0.9965};
  Axes3 gyro_markov_sigma2_dps2 = {1.0629e-6, 1.3810e-6, 5.8003e-7};
  Axes3 accel_static_bias_std_m_s2 = {0.25, 0.25, 0.35};  ///< MPU-6050 zero-g offsets (≈ 25-35 mg)
  Axes3 gyro_static_bias_std_dps = {1.0, 1.0, 1.0};
  /// Table 2.2 slopes, LSB/°C at ±2 g and ±250 °/s (converted to SI internally).
  Axes3 accel_temperature_slope_lsb_per_c = {10.906, -9.1273, -7.2778};  ///< IMU1
  Axes3 gyro_temperature_slope_lsb_per_c = {-5.0286, 10.55, 2.3697};
};

/// Table 2.2's IMU2 slopes on the Table 2.9 / 2.11 noise.
ChipErrorConfig thesis_chip2_errors() noexcept;

struct SensorModelConfig {
  double accel_range_g = 4.0;     ///< ±g full scale (MPU-6050: 2, 4, 8, 16)
  double gyro_range_dps = 500.0;  ///< ±°/s full scale (250, 500, 1000, 2000)
  bool dual_chip = true;
  ChipErrorConfig chip1;
  ChipErrorConfig chip2 = thesis_chip2_errors();
  double common_mode_share = 0.4;        ///< 0..1, see the file comment
  double markov_reference_rate_hz = 100.0;  ///< rate the Markov φ, σ² are given at
  bool randomize_errors = true;  ///< draw static biases, slope factors, mountings from the seed
  double temperature_slope_spread = 0.5;  ///< per device, slopes × uniform [1 − s, 1 + s]
  double mounting_error_max_deg = 0.0;    ///< chip 1 → segment: random axis, angle ≤ this
  double chip2_misalignment_max_deg = 0.5;  ///< on top of 180° about chip 1's x
  double ambient_temperature_c = 25.0;
  double warm_up_c = 0.0;                   ///< device temperature rises by this …
  double warm_up_time_constant_s = 600.0;   ///< … with this time constant
  double chip_temperature_offset_std_c = 0.5;
  double temperature_noise_std_c = 0.02;
  double temperature_reference_c = 25.0;  ///< temperature where the slope effect is zero
  double timestamp_jitter_std_us = 20.0;  ///< clamped to ±3σ
  double device_stagger_us = 150.0;       ///< device i is stamped i·this after the tick
  double sample_loss_probability = 0.0;   ///< per device sample
  double sample_loss_burst_mean = 1.0;    ///< mean length of a loss burst (geometric)
};

/// Throws std::invalid_argument naming the field when the config cannot work at rate_hz.
void validate(const SensorModelConfig& config, double rate_hz);

/// Register scale factors (formats.md §1: LSB/g = 32768 / range_g, LSB/(°/s) = 32768 / range).
double accel_lsb_per_m_s2(double range_g) noexcept;
double gyro_lsb_per_rad_s(double range_dps) noexcept;
/// Round to nearest and saturate to int16. // rt-safe
double to_register(double value_si, double lsb_per_unit) noexcept;
/// TEMP_OUT register (°C = raw / 340 + 36.53), rounded and saturated. // rt-safe
double temperature_register(double temperature_c) noexcept;

/// A first-order Gauss-Markov process x_i = φ·x_{i−1} + w_i (thesis eq. 2.7).
struct MarkovProcess {
  double phi = 0.0;
  double drive_std = 0.0;
  double value = 0.0;
  /// From φ and σ_w² given at reference_rate_hz, rescaled to rate_hz keeping the stationary
  /// variance σ_w² / (1 − φ²); starts from a stationary draw.
  void configure(double phi_ref, double sigma2_ref, double reference_rate_hz, double rate_hz,
                 double variance_scale, Random& rng) noexcept;
  double step(Random& rng) noexcept {  // rt-safe
    value = phi * value + drive_std * rng.normal();
    return value;
  }
};

/// A chip's error in its own axes at one sample (SI), kept for tests and for scoring.
struct ChipErrors {
  Vec3 accel_m_s2 = Vec3::Zero();
  Vec3 gyro_rad_s = Vec3::Zero();
  Vec3 accel_markov_m_s2 = Vec3::Zero();
  Vec3 gyro_markov_rad_s = Vec3::Zero();
  Vec3 accel_static_m_s2 = Vec3::Zero();
  Vec3 gyro_static_rad_s = Vec3::Zero();
  double temperature_c = 0.0;
};

struct DeviceMounting {
  Quat chip1_to_segment = Quat::Identity();
  Quat chip2_to_chip1 = Quat::Identity();
};

/// One simulated yIMU device on one segment.
class DeviceSensor {
 public:
  DeviceSensor(const SensorModelConfig& config, DeviceId device, double rate_hz,
               std::uint64_t seed);

  /// Samples the segment's motion at time_s since the start (device temperature), stamped
  /// tick_stamp_ns (+ stagger + jitter). Returns false when the sample is lost (its sequence
  /// number is still used). // rt-safe
  bool sample(const SegmentTruth& segment, double time_s, std::int64_t tick_stamp_ns,
              DeviceSample& out) noexcept;

  const DeviceMounting& mounting() const noexcept { return mounting_; }
  const ChipErrors& errors(int chip) const noexcept { return errors_[chip == 2 ? 1 : 0]; }
  /// The error-free reading of chip 1 (SI, chip axes) of the last sample.
  const ChipReading& ideal_chip1() const noexcept { return ideal_chip1_; }
  std::uint64_t lost_count() const noexcept { return lost_; }

 private:
  struct AxisProcesses {
    std::array<MarkovProcess, 3> accel_markov, gyro_markov;
    Axes3 accel_white_std{}, gyro_white_std{};  // SI
  };
  void configure_processes(AxisProcesses& p, const ChipErrorConfig& e, double share, Random& rng);
  void chip_errors(int chip, double temperature_c, ChipErrors& out) noexcept;

  SensorModelConfig config_;
  DeviceId device_;
  double rate_hz_;
  Random rng_;
  DeviceMounting mounting_;
  Mat3 segment_to_chip1_ = Mat3::Identity();
  Mat3 chip1_to_chip2_ = Mat3::Identity();
  AxisProcesses common_;
  std::array<AxisProcesses, 2> own_;
  std::array<Vec3, 2> accel_static_m_s2_{}, gyro_static_rad_s_{};
  std::array<Vec3, 2> accel_slope_m_s2_per_c_{}, gyro_slope_rad_s_per_c_{};
  std::array<double, 2> temperature_offset_c_{};
  std::array<ChipErrors, 2> errors_{};
  ChipReading ideal_chip1_{};
  double accel_lsb_ = 0.0, gyro_lsb_ = 0.0;
  std::uint16_t seq_ = 0;
  int loss_burst_left_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace hesa::sim

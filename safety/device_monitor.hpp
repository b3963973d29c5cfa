// Per-IMU stream and plausibility monitor (S12, S19, S20, S21, S22, S23, S24). Pure, rt-safe.
// It only judges; the Supervisor turns a verdict into latched faults and events.
#pragma once

#include <array>
#include <cstdint>

#include "common/tick.hpp"
#include "safety/safety_config.hpp"
#include "safety/supervisor_types.hpp"
#include "safety/window_counter.hpp"

namespace hesa::safety {

struct DeviceMonitorState {
  bool seen = false;           ///< a valid sample has arrived at least once
  bool have_previous = false;  ///< previous sample (valid or not) for S19/S20/S21
  std::int64_t previous_stamp_ns = 0;
  std::uint16_t previous_seq = 0;
  std::int64_t last_valid_stamp_ns = 0;
  std::array<double, 12> previous_values{};
  std::int64_t stuck_run = 0;        ///< consecutive samples with every axis unchanged
  double disagreement_time_s = 0.0;  ///< S23 sustain timer
  /// S23: the chips' disagreement over the last tick that brought samples of this device.
  double disagreement_accel_m_s2 = 0.0;
  double disagreement_gyro_rad_s = 0.0;
  WindowCounterState saturation;         ///< S22: saturated samples / samples
  std::uint64_t lost_samples_total = 0;  ///< S20 counter (gaps + batch drops)
  std::uint64_t invalid_stamps_total = 0;
};

/// What the monitor found this tick. `value`/`threshold` pairs are in SI units.
struct DeviceVerdict {
  bool fresh = false;  ///< a valid sample no older than the timeout
  bool stale = false;  ///< S12: armed and older than the timeout
  double age_s = 0.0;
  bool bad_timestamp = false;  ///< S19: a sample this tick was backward or jumped
  double bad_timestamp_step_s = 0.0;
  bool non_finite = false;   ///< a sample value was NaN/Inf (sample invalid)
  bool sample_loss = false;  ///< S20: a gap longer than the burst limit
  std::uint32_t largest_gap = 0;
  bool stuck = false;      ///< S21
  bool saturated = false;  ///< S22: share above the limit over the last second
  double saturation_share = 0.0;
  bool disagreement_warning = false;  ///< S23: disagreeing now
  bool disagreement = false;          ///< S23: sustained
  double disagreement_accel_m_s2 = 0.0;
  double disagreement_gyro_rad_s = 0.0;
  bool orientation_invalid = false;  ///< S24
  double quaternion_norm_error = 0.0;
  // Index in the batch of the sample that showed it first (kNoSample: none this tick).
  std::uint8_t bad_timestamp_sample = kNoSample;
  std::uint8_t non_finite_sample = kNoSample;
  std::uint8_t sample_loss_sample = kNoSample;
  std::uint8_t stuck_sample = kNoSample;
  std::uint8_t last_sample = kNoSample;  ///< the newest sample of the batch
};

class DeviceMonitor {
 public:
  DeviceMonitor() = default;
  DeviceMonitor(const SafetyConfig& config, double period_s) noexcept;

  /// Judges one tick of one device. `armed`: the stream watchdog runs even if no sample was
  /// ever seen (the supervisor arms every present device when it leaves boot). rt-safe.
  void update(const DeviceBatch& batch, const DeviceHealth& health, std::int64_t tick_stamp_ns,
              bool armed, DeviceMonitorState& state, DeviceVerdict& verdict) const noexcept;

 private:
  double period_s_ = 0.001;
  std::int64_t stream_timeout_ns_ = 0;
  std::int64_t jump_limit_ns_ = 0;
  std::uint32_t burst_limit_ = 0;
  std::int64_t stuck_limit_ = 0;
  double saturation_share_limit_ = 0.0;
  double disagreement_accel_m_s2_ = 0.0;
  double disagreement_gyro_rad_s_ = 0.0;
  double disagreement_time_s_ = 0.0;
  double quaternion_norm_error_limit_ = 0.0;
  WindowCounter window_;
};

}  // namespace hesa::safety

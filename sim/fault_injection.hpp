// Fault injection for the closed-loop simulator: every fault kind of SAFETY.md's sensor, timing
// and communication sections, applied at a chosen time to what the controller sees (device
// samples, actuator feedback, bus state, operator link, tick timing) or to the simulated
// hardware (drive emulators, wearer). The simulator calls the hooks in tick order.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/body.hpp"
#include "common/imu_sample.hpp"
#include "common/tick.hpp"

namespace hesa::sim {

enum class FaultKind : std::uint8_t {
  kImuDropout = 0,        ///< S12: a device stops delivering samples
  kImuStuck,              ///< S21: the same raw values on every axis
  kImuSaturation,         ///< S22: a channel pinned at full scale
  kImuNan,                ///< S3/S24: non-finite values in the samples
  kTimestampJump,         ///< S19: the device clock jumps forward
  kDeadChip,              ///< S23: one chip of a dual-chip device reads zero
  kChipDisagreement,      ///< S23: chip 2 biased away from chip 1
  kSequenceGaps,          ///< S20: bursts of lost samples
  kFeedbackLoss,          ///< S12: the drive stops answering
  kBusOff,                ///< S28: the CAN controller goes bus-off
  kDriveFault,            ///< S30: the drive reports an error code
  kDriveOverTemperature,  ///< S9: the drive heats beyond its hard limit
  kControlOverrun,        ///< S11: consecutive deadline overruns
  kRangeOfMotion,         ///< S6/S7: the thigh is pushed beyond the flexion limit
  kOverspeed,             ///< S8: hip angular speed above the limit
  kEmergencyStop,         ///< S16
  kOperatorLinkLoss,      ///< S18
};
inline constexpr std::size_t kFaultKindCount = 17;
inline constexpr std::array<std::string_view, kFaultKindCount> kFaultKindNames = {
    "imu_dropout",       "imu_stuck",       "imu_saturation",    "imu_nan",
    "timestamp_jump",    "dead_chip",       "chip_disagreement", "sequence_gaps",
    "feedback_loss",     "bus_off",         "drive_fault",       "drive_over_temperature",
    "control_overrun",   "range_of_motion", "overspeed",         "emergency_stop",
    "operator_link_loss"};
std::optional<FaultKind> fault_kind_from_name(std::string_view name) noexcept;

struct FaultSpec {
  FaultKind kind = FaultKind::kImuDropout;
  double start_s = 0.0;                     ///< simulated time of onset
  double duration_s = 1e9;                  ///< how long the fault condition lasts (then it clears)
  DeviceId device = DeviceId::kThighRight;  ///< for device faults
  Side side = Side::kRight;                 ///< for drive and motion faults
};

/// Parses "KIND@START[+DURATION][:DEVICE|SIDE]", e.g. "imu_dropout@12.5+0.5:thigh_left".
FaultSpec parse_fault_spec(const std::string& text);

/// Throws std::invalid_argument when `fault` starts at or after the end of a scenario of
/// `scenario_duration_s` (it would never be injected and the run would report success).
void check_fault_within(const FaultSpec& fault, double scenario_duration_s,
                        const std::string& scenario_name);

/// What the simulated hardware must do this tick because of active faults.
struct HardwareFaults {
  std::array<bool, kSideCount> drive_silent{};
  std::array<std::uint8_t, kSideCount> drive_error_code{};
  std::array<double, kSideCount> drive_temperature_c{};     ///< NaN: leave to the thermal model
  std::array<double, kSideCount> external_hip_torque_nm{};  ///< pushes the wearer's thigh
  bool bus_off = false;
};

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<FaultSpec> faults, double accel_range_g, double gyro_range_dps,
                         SampleUnits units);
  /// The faults active at time t.
  bool active(const FaultSpec& f, double t_s) const noexcept {
    return t_s >= f.start_s && t_s < f.start_s + f.duration_s;
  }
  /// Alters or removes one device sample; false drops it. rt-safe.
  bool apply_sample(DeviceSample& sample, double t_s) noexcept;
  /// Alters what the shell hands the Cycle (operator, timing, bus state). rt-safe.
  void apply_tick(TickInput& in, double t_s) noexcept;
  /// Hardware-side effects. rt-safe.
  HardwareFaults hardware(double t_s) const noexcept;
  const std::vector<FaultSpec>& faults() const noexcept { return faults_; }

 private:
  std::vector<FaultSpec> faults_;
  double accel_full_scale_;
  double gyro_full_scale_;
  SampleUnits units_;
  std::array<std::int64_t, kDeviceCount> jump_ns_{};
  std::array<bool, kDeviceCount> stuck_valid_{};
  std::array<DeviceSample, kDeviceCount> stuck_sample_{};
  std::uint64_t gap_counter_ = 0;
};

}  // namespace hesa::sim

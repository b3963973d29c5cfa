// Fault and limit codes. Errors on the tick are values (CONVENTIONS.md): a fault is a bit in a
// FaultSet, latched by the supervisor; a limit is a bit in a LimitSet, active for one tick.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hesa {

/// Latching faults. Each names the SAFETY.md requirement that raises it.
enum class Fault : std::uint64_t {
  kNone = 0,
  kTorqueNonFinite = 1ull << 0,        ///< S3: non-finite torque command
  kMeasuredOverTorque = 1ull << 1,     ///< S2: measured torque > 1.15·τ_max for N ticks
  kRangeOfMotion = 1ull << 2,          ///< S7: soft limit overshot by more than the margin
  kDriveOverTemperature = 1ull << 3,   ///< S9: hard temperature limit
  kDeadlineOverrun = 1ull << 4,        ///< S11
  kImuStale = 1ull << 5,               ///< S12/S21: no fresh IMU sample, or a stuck sensor
  kActuatorFeedbackStale = 1ull << 6,  ///< S12
  kEmergencyStop = 1ull << 7,          ///< S16
  kSampleLoss = 1ull << 8,             ///< S20: burst of lost samples
  kImuSaturated = 1ull << 9,           ///< S22 (degradation, held as a fault while active)
  kChipDisagreement = 1ull << 10,      ///< S23
  kOrientationInvalid = 1ull << 11,    ///< S24
  kTrunkAbnormal = 1ull << 12,         ///< S27: possible fall
  kCanBusOff = 1ull << 13,             ///< S28
  kDriveFault = 1ull << 14,            ///< S30: drive error code or EMCY
  kBadTimestamp = 1ull << 15,          ///< S19: invalid timestamps on a device stream
  kOperatorLinkLost = 1ull << 16,      ///< S18
  kDriveNotEnabled = 1ull << 17,       ///< drive dropped out of its enabled state while assisting
  kSignCheckFailed = 1ull << 18,       ///< S10
  kConfigInvalid = 1ull << 19,         ///< S34
  kCanFrameRejected = 1ull << 20,      ///< S29: burst of rejected frames
};
inline constexpr std::size_t kFaultBitCount = 21;

/// Names used in the replay-out `faults` column and in event logs (stable: part of the format).
inline constexpr std::array<std::string_view, kFaultBitCount> kFaultNames = {
    "torque_non_finite", "measured_over_torque", "range_of_motion", "drive_over_temperature",
    "deadline_overrun",  "imu_stale",            "actuator_feedback_stale",
    "emergency_stop",    "sample_loss",          "imu_saturated",
    "chip_disagreement", "orientation_invalid",  "trunk_abnormal",
    "can_bus_off",       "drive_fault",          "bad_timestamp",
    "operator_link_lost", "drive_not_enabled",   "sign_check_failed",
    "config_invalid",    "can_frame_rejected"};

/// Non-latching limit activations of one tick (S1, S4, S6, S8, S9 derating, …).
enum class Limit : std::uint32_t {
  kNone = 0,
  kTorqueMagnitude = 1u << 0,  ///< S1
  kTorqueRate = 1u << 1,       ///< S4
  kRangeOfMotion = 1u << 2,    ///< S6
  kSpeed = 1u << 3,            ///< S8
  kTemperatureDerate = 1u << 4,  ///< S9
  kRamp = 1u << 5,             ///< S5 ramp in progress
  kNotWalking = 1u << 6,       ///< S26: gait not confident
  kChipDisagreementWarning = 1u << 7,  ///< S23 before it is sustained
  kCanErrorPassive = 1u << 8,  ///< S28 warning
  kOverrunCounted = 1u << 9,   ///< S11 single overrun
  kLinkLossRamp = 1u << 10,    ///< S18 ramp-down
};
inline constexpr std::size_t kLimitBitCount = 11;
inline constexpr std::array<std::string_view, kLimitBitCount> kLimitNames = {
    "torque_magnitude", "torque_rate", "range_of_motion", "speed", "temperature_derate",
    "ramp", "not_walking", "chip_disagreement_warning", "can_error_passive", "overrun_counted",
    "link_loss_ramp"};

/// A small bit set over an enum of single-bit values.
template <typename Enum>
class BitSet {
 public:
  using Bits = std::underlying_type_t<Enum>;
  constexpr BitSet() noexcept = default;
  constexpr explicit BitSet(Bits bits) noexcept : bits_(bits) {}
  constexpr BitSet(Enum e) noexcept : bits_(static_cast<Bits>(e)) {}  // NOLINT: implicit by design
  constexpr void set(Enum e) noexcept { bits_ |= static_cast<Bits>(e); }
  constexpr void clear(Enum e) noexcept { bits_ &= static_cast<Bits>(~static_cast<Bits>(e)); }
  constexpr void merge(BitSet other) noexcept { bits_ |= other.bits_; }
  constexpr bool test(Enum e) const noexcept { return (bits_ & static_cast<Bits>(e)) != 0; }
  constexpr bool any() const noexcept { return bits_ != 0; }
  constexpr bool none() const noexcept { return bits_ == 0; }
  constexpr Bits bits() const noexcept { return bits_; }
  constexpr int count() const noexcept { return std::popcount(bits_); }
  friend constexpr bool operator==(BitSet, BitSet) noexcept = default;

 private:
  Bits bits_ = 0;
};

using FaultSet = BitSet<Fault>;
using LimitSet = BitSet<Limit>;

/// Name of a single-bit fault ("" for kNone or a multi-bit value).
constexpr std::string_view fault_name(Fault f) noexcept {
  const auto bits = static_cast<std::uint64_t>(f);
  if (bits == 0 || std::popcount(bits) != 1) return {};
  const auto i = static_cast<std::size_t>(std::countr_zero(bits));
  return i < kFaultBitCount ? kFaultNames[i] : std::string_view{};
}

constexpr std::string_view limit_name(Limit l) noexcept {
  const auto bits = static_cast<std::uint32_t>(l);
  if (bits == 0 || std::popcount(bits) != 1) return {};
  const auto i = static_cast<std::size_t>(std::countr_zero(bits));
  return i < kLimitBitCount ? kLimitNames[i] : std::string_view{};
}

/// Calls fn(Fault) for each set bit, lowest first.
template <typename Fn>
constexpr void for_each_fault(FaultSet set, Fn&& fn) {
  for (std::size_t i = 0; i < kFaultBitCount; ++i) {
    const auto f = static_cast<Fault>(1ull << i);
    if (set.test(f)) fn(f);
  }
}

}  // namespace hesa

// Orientation filter: the thesis's quaternion complementary filter (Shetty 2016, 2.3.1–2.3.3)
// made robust. Gyroscope strapdown integration in an inertial frame, plus a tilt correction that
// rotates a low-passed specific-force direction (filtered in that inertial frame) exactly onto
// the world vertical; the gyro bias is learned while the device rests; samples whose specific
// force is far from 1 g get less weight. Gyroscope + accelerometer only: the world heading is
// arbitrary. The method follows the published idea of VQF's tilt correction (Laidig & Seel,
// Information Fusion 2023); the code is our own. docs/orientation-filter.md explains each choice.
#pragma once

#include <cstdint>

#include "common/math_types.hpp"
#include "common/schema.hpp"

namespace hesa::estimation {

/// Constant while running; every field has its unit. Derived coefficients are computed in the
/// constructor (and again only when the time step changes).
struct OrientationFilterConfig {
  /// Time constant of the tilt correction: the second-order Butterworth low-pass applied to the
  /// specific force in the inertial frame has its cut-off at 1 / (2π·τ).
  double accel_time_constant_s = 2.0;
  /// Accelerometer trust: the deviation of |specific force| from 1 g, low-passed with this time
  /// constant (so a whole movement or impact episode is weighted alike; a per-sample weight
  /// would censor one side of the acceleration cycle and bias the gravity estimate) ...
  double accel_trust_time_constant_s = 1.0;
  /// ... rising with this (shorter) time constant, so trust drops quickly at an impact and
  /// returns slowly: an envelope of the deviation ...
  double accel_trust_attack_time_constant_s = 0.05;
  /// ... below this means full trust ...
  double accel_trust_full_m_s2 = 50.0;
  /// ... at or beyond this no trust (linear in between). Impacts, walking heel strikes.
  double accel_trust_zero_m_s2 = 100.0;
  /// Duration of the initial averaging of the specific force (initialisation from gravity).
  double init_time_s = 1.0;
  /// Rest detector: time constant of the low-passes of gyro, accel and their squared deviations.
  double rest_filter_time_constant_s = 0.5;
  /// Rest detector: RMS gyro deviation from its low-pass below this ...
  double rest_gyro_threshold_rad_s = 0.035;
  /// ... and RMS accel deviation below this ...
  double rest_accel_threshold_m_s2 = 0.5;
  /// ... and the low-passed gyro (a bias, if at rest) below this on every axis (an uncalibrated
  /// MPU6050's zero-rate offset is within ±20 °/s) ...
  double rest_gyro_bias_max_rad_s = 0.37;
  /// ... all held for this long: the device is at rest.
  double rest_min_time_s = 1.5;
  /// At rest, the bias estimate follows the gyro with this time constant.
  double bias_time_constant_s = 2.0;
  /// In motion, the bias integrates the tilt correction seen in sensor axes with this time
  /// constant (only the components about horizontal world axes are observable; 0: off) ...
  double motion_bias_time_constant_s = 600.0;
  /// ... and stays within this of the last rest estimate on each axis.
  double motion_bias_limit_rad_s = 0.035;
  /// Time step the constructor computes the coefficients for (other steps recompute them).
  double nominal_time_step_s = 0.001;
  /// A time step outside (0, this] is rejected (sample ignored, kBadTimeStep).
  double max_time_step_s = 0.1;
  /// S24: quaternion norm error (before renormalisation) that sets kNormError.
  double norm_error_limit = 0.01;
  /// S24: low-passed specific force further than this from 1 g sets kGravityImplausible.
  double gravity_plausible_deviation_m_s2 = 2.5;
  /// |gyro| on any axis at or above this counts as saturated (0: not checked).
  double gyro_saturation_rad_s = 0.0;
  /// |accel| on any axis at or above this counts as saturated (0: not checked); a saturated
  /// specific force is not used for the tilt correction.
  double accel_saturation_m_s2 = 0.0;
};

/// Adds the `orientation` keys (all optional, defaults as in OrientationFilterConfig).
void describe(schema::Section& section, OrientationFilterConfig& config);

/// Throws std::invalid_argument naming the key when a value is out of its range or the
/// combination is inconsistent (trust_full ≥ trust_zero). The constructor calls it.
void validate(const OrientationFilterConfig& config);

/// Per-update flags (bits of OrientationFilterState::flags).
enum class OrientationFlag : std::uint32_t {
  kNone = 0,
  kNotInitialised = 1u << 0,      ///< no accepted sample yet: the output is the identity
  kInputNonFinite = 1u << 1,      ///< NaN/Inf in this sample: ignored
  kBadTimeStep = 1u << 2,         ///< dt non-finite, ≤ 0 or > max_time_step_s: ignored
  kAccelDistrusted = 1u << 3,     ///< |a| far from 1 g: this sample's accel weight < 1
  kGyroSaturated = 1u << 4,       ///< a gyro axis at the saturation limit
  kAccelSaturated = 1u << 5,      ///< an accel axis at the saturation limit: accel not used
  kNormError = 1u << 6,           ///< S24: the quaternion norm drifted beyond the limit
  kStateNonFinite = 1u << 7,      ///< the update would have produced a non-finite state: ignored
  kGravityImplausible = 1u << 8,  ///< S24: low-passed |a| far from 1 g (judged after init)
  kInitialising = 1u << 9,        ///< within init_time_s of the first sample (not an invalid flag)
};
constexpr std::uint32_t operator|(OrientationFlag a, OrientationFlag b) noexcept {
  return static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b);
}
constexpr std::uint32_t operator|(std::uint32_t a, OrientationFlag b) noexcept {
  return a | static_cast<std::uint32_t>(b);
}
constexpr bool has_flag(std::uint32_t flags, OrientationFlag f) noexcept {
  return (flags & static_cast<std::uint32_t>(f)) != 0;
}
/// Flags that mean "the output is not trustworthy" (S24).
inline constexpr std::uint32_t kOrientationInvalidFlags =
    OrientationFlag::kNotInitialised | OrientationFlag::kNormError |
    OrientationFlag::kStateNonFinite | OrientationFlag::kGravityImplausible;

/// Everything the filter remembers: set_state(state()) restores it exactly.
struct OrientationFilterState {
  // Outputs.
  Quat sensor_to_world = Quat::Identity();  ///< world z up, heading arbitrary
  Vec3 gyro_bias_rad_s = Vec3::Zero();      ///< estimated gyro bias, sensor axes
  /// The bias at the last rest (or as given by set_gyro_bias): the motion estimate's centre.
  Vec3 rest_gyro_bias_rad_s = Vec3::Zero();
  /// The motion estimate's increment found at the last sample, added at the next one.
  Vec3 motion_bias_step_rad_s = Vec3::Zero();
  bool at_rest = false;
  bool initialised = false;
  std::uint32_t flags = static_cast<std::uint32_t>(OrientationFlag::kNotInitialised);
  double accel_weight = 0.0;          ///< trust given to the last sample's accel, 0…1
  double gravity_lowpass_m_s2 = 0.0;  ///< |low-passed specific force| (≈ 9.81 when healthy)
  double norm_error = 0.0;            ///< |‖q‖ − 1| measured before the last renormalisation
  std::uint64_t accepted_samples = 0;
  std::uint64_t ignored_samples = 0;
  // Internals.
  Quat sensor_to_inertial = Quat::Identity();  ///< gyro strapdown integration
  Quat inertial_to_world = Quat::Identity();   ///< tilt correction
  Vec3 accel_lowpass_in_inertial_m_s2 = Vec3::Zero();
  /// Butterworth state beside its output (increment form of the transposed direct form II:
  /// zero in the steady state).
  Vec3 accel_filter_memory1 = Vec3::Zero();
  Vec3 accel_filter_memory2 = Vec3::Zero();
  double init_elapsed_s = 0.0;
  std::uint64_t init_samples = 0;
  Vec3 rest_gyro_lowpass_rad_s = Vec3::Zero();
  Vec3 rest_accel_lowpass_m_s2 = Vec3::Zero();
  double rest_gyro_deviation_sq = 0.0;   ///< low-passed |ω − ω̄|², (rad/s)²
  double rest_accel_deviation_sq = 0.0;  ///< low-passed |a − ā|², (m/s²)²
  double rest_elapsed_s = 0.0;
  double accel_deviation_lowpass_m_s2 = 0.0;  ///< low-passed | |a| − 1 g |

  /// World +z (against gravity) in sensor axes: R(sensor_to_world)ᵀ·z, the third row of the
  /// rotation matrix (computed when asked: the control path does not need it every sample).
  Vec3 up_in_sensor() const noexcept {
    const double qx = sensor_to_world.x(), qy = sensor_to_world.y(), qz = sensor_to_world.z(),
                 qw = sensor_to_world.w();
    return Vec3(2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx),
                1.0 - 2.0 * (qx * qx + qy * qy));
  }
};

class OrientationFilter {
 public:
  /// Throws std::invalid_argument on an invalid config (see validate()).
  explicit OrientationFilter(const OrientationFilterConfig& config);

  /// One sample: angular rate (sensor axes, rad/s), specific force (sensor axes, m/s², +g up
  /// at rest), time since the previous sample. Never produces NaN: bad samples are ignored and
  /// flagged. // rt-safe
  void update(const Vec3& gyro_rad_s, const Vec3& accel_m_s2, double dt_s) noexcept;

  const OrientationFilterState& state() const noexcept { return state_; }  // rt-safe
  /// Restores a state (replay, tests). A non-unit quaternion in it is reported by kNormError on
  /// the next update and renormalised. // rt-safe
  void set_state(const OrientationFilterState& state) noexcept { state_ = state; }
  /// Starts from a known gyro bias (a calibration, a rest period measured beforehand): the
  /// estimate and the centre of its motion range. // rt-safe
  void set_gyro_bias(const Vec3& bias_rad_s) noexcept {
    state_.gyro_bias_rad_s = bias_rad_s;
    state_.rest_gyro_bias_rad_s = bias_rad_s;
    state_.motion_bias_step_rad_s.setZero();
  }
  /// Back to the state before the first sample. // rt-safe
  void reset() noexcept { state_ = OrientationFilterState{}; }
  const OrientationFilterConfig& config() const noexcept { return config_; }

 private:
  struct Biquad {
    double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  };
  void prepare_coefficients(double dt_s) noexcept;
  /// The update; kSteady: initialised, initial averaging over, inputs finite, dt valid.
  template <bool kSteady>
  [[gnu::always_inline]] void step(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                                   double dt_s) noexcept;
  /// step<false>, out of line: the rare cases do not crowd the steady one.
  [[gnu::cold, gnu::noinline]] void step_general(const Vec3& gyro_rad_s, const Vec3& accel_m_s2,
                                                 double dt_s) noexcept;

  OrientationFilterConfig config_;
  double accel_trust_inverse_span_ = 0.0;
  double rest_gyro_threshold_sq_ = 0.0;   ///< rest_gyro_threshold_rad_s², (rad/s)²
  double rest_accel_threshold_sq_ = 0.0;  ///< rest_accel_threshold_m_s2², (m/s²)²
  // Coefficient cache, a pure function of coefficient_dt_s_ (so not part of the state).
  double coefficient_dt_s_ = 0.0;
  Biquad accel_lowpass_;
  double rest_alpha_ = 0.0;
  double trust_alpha_ = 0.0;
  double trust_attack_alpha_ = 0.0;
  double bias_alpha_ = 0.0;
  double motion_bias_gain_ = 0.0;  ///< 1 / motion_bias_time_constant_s (0: off)
  OrientationFilterState state_;
};

}  // namespace hesa::estimation

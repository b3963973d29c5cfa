// The simulated wearer: walking kinematics of the torso and both thighs, stepped one tick at a
// time, with the truth that the estimation is scored against. Every angle and position is a Jet
// (value, rate, acceleration), so each segment's angular velocity and each sensor point's
// specific force are analytic.
//
// Frames (REFERENCE.md §1): world x forward at heading 0, y left, z up. Segment frames x
// anterior, y superior, z to the wearer's right. Hip angles: R_thigh = R_torso · R_rel with
// R_rel = Rz(flex)·Rx(add)·Ry(rot) on the right and Rz(flex)·Rx(−add)·Ry(−rot) on the left.
//
// Closed loop: with hip_plant.enabled the thigh's flexion is a state that follows the
// intended trajectory through a spring-damper (stiffness, damping, inertia), and the exoskeleton
// torque passed to step() changes the motion. With zero torque it tracks the intention exactly.
#pragma once

#include <array>
#include <cstdint>

#include "common/body.hpp"
#include "common/math_types.hpp"
#include "sim/gait_model.hpp"
#include "sim/scenario.hpp"

namespace hesa::sim {

struct BodyGeometry {
  double pelvis_height_m = 0.95;  ///< pelvis origin above the ground when standing
  double leg_length_m = 0.90;     ///< hip to ground (weight shift → hip adduction)
  Vec3 torso_sensor_in_torso_m{-0.12, 0.25, 0.0};         ///< on the back, above the pelvis
  Vec3 right_hip_in_torso_m{0.0, -0.08, 0.09};            ///< left: z mirrored
  Vec3 right_thigh_sensor_in_thigh_m{0.02, -0.20, 0.08};  ///< lateral thigh; left: z mirrored
};

struct HipPlantConfig {
  bool enabled = false;
  double stiffness_nm_per_rad = 150.0;  ///< how firmly the wearer holds their intention
  double damping_nm_s_per_rad = 10.0;
  double thigh_inertia_kg_m2 = 0.35;  ///< leg about the hip
};

struct StandingSwayConfig {
  double pitch_amplitude_deg = 0.6;  ///< whole-body sway about the ankles, anterior-posterior
  double roll_amplitude_deg = 0.35;  ///< medio-lateral
};

struct WearerConfig {
  GaitConfig gait;
  BodyGeometry body;
  HipPlantConfig hip_plant;
  StandingSwayConfig sway;
  double speed_natural_frequency_rad_s = 1.5;  ///< speed follows the command (3rd order)
  /// Start / stop transient: 90 % in ≈ 1.8 s, peak forward acceleration ≈ 2.5 m/s² at 1.2 m/s.
  double walk_intensity_natural_frequency_rad_s = 3.0;
  double turn_natural_frequency_rad_s = 3.0;
  double weight_shift_natural_frequency_rad_s = 4.0;
  double walking_threshold = 0.5;  ///< walk intensity (0..1) above which the truth says walking
};

struct SegmentTruth {
  Quat segment_to_world = Quat::Identity();
  Vec3 angular_velocity_rad_s = Vec3::Zero();       ///< segment axes
  Vec3 angular_acceleration_rad_s2 = Vec3::Zero();  ///< segment axes
  Vec3 specific_force_m_s2 = Vec3::Zero();  ///< at the sensor point, segment axes (+g up at rest)
  Vec3 sensor_position_m = Vec3::Zero();    ///< world
  Vec3 sensor_velocity_m_s = Vec3::Zero();  ///< world
  Vec3 sensor_acceleration_m_s2 = Vec3::Zero();  ///< world (without gravity)
};

struct LegTruth {
  double phase = 0.0;  ///< 0 ≤ phase < 1, 0 at this leg's heel strike (meaningful if walking)
  bool walking = false;
  bool heel_strike = false;  ///< this leg's heel struck during the last step()
  double hip_flexion_rad = 0.0;
  double hip_adduction_rad = 0.0;
  double hip_internal_rotation_rad = 0.0;
  double hip_flexion_velocity_rad_s = 0.0;
  double intended_hip_flexion_rad = 0.0;  ///< differs from hip_flexion_rad only with the plant
};

struct BodyTruth {
  double time_s = 0.0;
  bool walking = false;
  double walk_intensity = 0.0;  ///< 0 standing … 1 walking (the start/stop transient)
  double speed_m_s = 0.0;       ///< forward speed of the pelvis, stride average
  double stride_frequency_hz = 0.0;
  double heading_rad = 0.0;                         ///< about world z, + = left
  std::array<SegmentTruth, kDeviceCount> segments;  ///< by DeviceId
  std::array<LegTruth, kSideCount> legs;            ///< by Side
};

/// Third-order critically damped follower (triple pole at the natural frequency): value, rate
/// and acceleration of a smoothed target, the acceleration continuous (finite jerk) even when
/// the target steps. A unit step peaks at 0.23·ω² acceleration.
struct Follower {
  double value = 0.0;
  double rate = 0.0;
  double accel = 0.0;
  Jet step(double target, double natural_frequency_rad_s, double dt_s) noexcept;  // rt-safe
};

struct WearerState {
  double time_s = 0.0;
  Follower speed, intensity, turn_rate, weight_shift, sway_scale;
  double heading_rad = 0.0;
  double phase_cycles = 0.0;               ///< right leg phase, unwrapped
  Vec3 forward_position_m = Vec3::Zero();  ///< world, integrated
  Vec3 forward_velocity_m_s = Vec3::Zero();
  std::array<double, kSideCount> plant_deflection_rad{};  ///< thigh flexion − intended
  std::array<double, kSideCount> plant_deflection_rate_rad_s{};
  std::array<double, 3> sway_phase_pitch_rad{};
  std::array<double, 3> sway_phase_roll_rad{};
};

class Wearer {
 public:
  Wearer(const WearerConfig& config, std::uint64_t seed);

  /// Advances by dt_s toward the command; exo_hip_torque_nm (by Side, + flexion) acts only
  /// with the hip plant enabled. // rt-safe
  void step(double dt_s, const WearerCommand& command,
            const std::array<double, kSideCount>& exo_hip_torque_nm = {}) noexcept;

  /// Puts the wearer at rest in the state the command asks for (walking at its speed, or
  /// standing with its sway and weight shift), without a start-up transient.
  void start_at(const WearerCommand& command) noexcept;

  const BodyTruth& truth() const noexcept { return truth_; }
  const WearerConfig& config() const noexcept { return config_; }
  const WearerState& state() const noexcept { return state_; }
  void set_state(const WearerState& state) noexcept;
  const HipFlexionProfile& profile() const noexcept { return profile_; }

 private:
  void compute_truth(const std::array<Jet, kSideCount>& flexion_rad, double dt_s) noexcept;
  std::array<Jet, kSideCount> intended_flexion_rad() const noexcept;
  /// A leg's phase minus the right leg's: 0 right, ½ + the step offset left.
  double leg_phase_offset(std::size_t side) const noexcept;

  WearerConfig config_;
  HipFlexionProfile profile_;
  WearerState state_;
  BodyTruth truth_;
  // Jets of the current tick (recomputed in step()).
  Jet speed_, intensity_, turn_rate_, shift_, sway_, phase_;
  std::array<double, kSideCount> previous_leg_phase_{};
};

}  // namespace hesa::sim

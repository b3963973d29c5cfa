// Kinematic consistency of the simulated wearer: rest, gyro integration, finite differences,
// gait timing, hip-angle convention, the closed-loop hip plant.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.hpp"
#include "sim/gait_model.hpp"
#include "sim/scenario.hpp"
#include "sim/wearer.hpp"

namespace hesa::sim {
namespace {

Scenario scenario_from(const char* text) { return parse_scenario(text, "test"); }

double angle_between_deg(const Quat& a, const Quat& b) {
  return rad_to_deg(a.angularDistance(b));
}

// Hip angles from the two orientations, intrinsic Z-X-Y (REFERENCE.md §1), left mirrored.
Vec3 hip_angles_from(const Quat& torso, const Quat& thigh, bool left) {
  const Mat3 r = (torso.conjugate() * thigh).toRotationMatrix();
  const double add = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  const double flex = std::atan2(-r(0, 1), r(1, 1));
  const double rot = std::atan2(-r(2, 0), r(2, 2));
  return left ? Vec3(flex, -add, -rot) : Vec3(flex, add, rot);
}

struct Recorded {
  std::vector<BodyTruth> truth;
  double dt_s;
};

Recorded run(const Scenario& s, double rate_hz, WearerConfig config = {}, std::uint64_t seed = 3) {
  Wearer w(config, seed);
  w.start_at(command_at(s, 0.0));
  Recorded r{{}, 1.0 / rate_hz};
  const auto n = static_cast<std::size_t>(std::llround(s.duration_s() * rate_hz));
  r.truth.reserve(n + 1);
  r.truth.push_back(w.truth());
  for (std::size_t k = 0; k < n; ++k) {
    w.step(r.dt_s, command_at(s, static_cast<double>(k) * r.dt_s));
    r.truth.push_back(w.truth());
  }
  return r;
}

TEST(SimKinematics, AtRestSpecificForceIsGravityUpAndRatesAreZero) {
  const auto rec = run(scenario_from("stand duration_s=5 sway=0"), 500.0);
  const BodyTruth& t = rec.truth.back();
  EXPECT_FALSE(t.walking);
  for (const SegmentTruth& s : t.segments) {
    const Vec3 f_world = s.segment_to_world * s.specific_force_m_s2;
    EXPECT_NEAR(f_world.x(), 0.0, 1e-6);
    EXPECT_NEAR(f_world.y(), 0.0, 1e-6);
    EXPECT_NEAR(f_world.z(), kStandardGravity_m_s2, 1e-6);
    EXPECT_LT(s.angular_velocity_rad_s.norm(), 1e-9);
    // Upright: the superior (y) axis carries almost all of gravity.
    EXPECT_GT(s.specific_force_m_s2.y(), 0.99 * kStandardGravity_m_s2);
  }
  // Standing pose: hip angles zero.
  for (const LegTruth& leg : t.legs) {
    EXPECT_NEAR(leg.hip_flexion_rad, 0.0, 1e-9);
    EXPECT_NEAR(leg.hip_adduction_rad, 0.0, 1e-9);
  }
}

const char* kMixed = R"(
stand duration_s=3
walk duration_s=8 speed_m_s=1.2
turn duration_s=6 speed_m_s=1.0 turn_deg_s=40
ramp duration_s=5 from_m_s=1.0 to_m_s=1.6
stop duration_s=4
stand duration_s=6 weight_shift_m=0.05 weight_shift_period_s=4
)";

TEST(SimKinematics, IntegratingTheGyroReproducesTheOrientation) {
  const auto rec = run(scenario_from(kMixed), 1000.0);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    Quat q = rec.truth.front().segments[d].segment_to_world;
    double worst_deg = 0.0;
    for (std::size_t k = 1; k < rec.truth.size(); ++k) {
      const Vec3 w = 0.5 * (rec.truth[k - 1].segments[d].angular_velocity_rad_s +
                            rec.truth[k].segments[d].angular_velocity_rad_s);
      const double angle = w.norm() * rec.dt_s;
      if (angle > 0.0) q = (q * Quat(Eigen::AngleAxisd(angle, w.normalized()))).normalized();
      worst_deg = std::max(worst_deg, angle_between_deg(q, rec.truth[k].segments[d].segment_to_world));
    }
    EXPECT_LT(worst_deg, 0.05) << "device " << d << " over " << rec.truth.back().time_s << " s";
  }
}

TEST(SimKinematics, AngularVelocityAndAccelerationMatchFiniteDifferences) {
  const auto rec = run(scenario_from(kMixed), 1000.0);
  double worst_rate = 0.0, worst_accel = 0.0, max_rate = 0.0, max_accel = 0.0;
  for (std::size_t k = 1; k + 1 < rec.truth.size(); ++k) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      const auto& prev = rec.truth[k - 1].segments[d];
      const auto& cur = rec.truth[k].segments[d];
      const auto& next = rec.truth[k + 1].segments[d];
      const Eigen::AngleAxisd delta(prev.segment_to_world.conjugate() * next.segment_to_world);
      const Vec3 w_fd = delta.axis() * delta.angle() / (2.0 * rec.dt_s);
      // prev→next rotation vector is in prev's frame; compare in prev's axes ≈ current axes.
      worst_rate = std::max(worst_rate, (w_fd - cur.angular_velocity_rad_s).norm());
      max_rate = std::max(max_rate, cur.angular_velocity_rad_s.norm());
      const Vec3 a_fd = (next.sensor_position_m - 2.0 * cur.sensor_position_m + prev.sensor_position_m) /
                        (rec.dt_s * rec.dt_s);
      worst_accel = std::max(worst_accel, (a_fd - cur.sensor_acceleration_m_s2).norm());
      max_accel = std::max(max_accel, cur.sensor_acceleration_m_s2.norm());
      const Vec3 v_fd = (next.sensor_position_m - prev.sensor_position_m) / (2.0 * rec.dt_s);
      EXPECT_LT((v_fd - cur.sensor_velocity_m_s).norm(), 0.01) << "k " << k << " device " << d;
    }
  }
  EXPECT_GT(max_rate, 2.0);   // the thighs really swing (> 115 °/s)
  EXPECT_GT(max_accel, 3.0);  // … and the sensors really accelerate
  EXPECT_LT(worst_rate, 0.02 * max_rate);
  EXPECT_LT(worst_accel, 0.1);
}

struct GaitEvents {
  std::array<std::vector<double>, kSideCount> heel_strike_s;
};

GaitEvents events(const Recorded& rec, double from_s) {
  GaitEvents e;
  for (const auto& t : rec.truth) {
    if (t.time_s < from_s) continue;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      if (t.legs[s].heel_strike) e.heel_strike_s[s].push_back(t.time_s);
    }
  }
  return e;
}

TEST(SimKinematics, HeelStrikeEveryStrideLegsHalfACycleApartPhaseMonotonic) {
  const auto rec = run(scenario_from("stand duration_s=1\nwalk duration_s=40 speed_m_s=1.2"), 500.0);
  const double period = 1.0 / stride_frequency_hz(GaitConfig{}, Jet::constant(1.2)).value;
  const GaitEvents e = events(rec, 15.0);  // speed settled
  for (std::size_t s = 0; s < kSideCount; ++s) {
    ASSERT_GE(e.heel_strike_s[s].size(), 20u);
    for (std::size_t i = 1; i < e.heel_strike_s[s].size(); ++i) {
      EXPECT_NEAR(e.heel_strike_s[s][i] - e.heel_strike_s[s][i - 1], period, 0.005);
    }
  }
  // Left heel strikes half a stride after the right ones.
  for (double left : e.heel_strike_s[index(Side::kLeft)]) {
    double best = 1e9;
    for (double right : e.heel_strike_s[index(Side::kRight)]) {
      if (right < left) best = std::min(best, left - right);
    }
    if (best < 1e8) {
      EXPECT_NEAR(best, 0.5 * period, 0.005);
    }
  }
  // Phase increases between heel strikes and restarts at them.
  for (std::size_t k = 1; k < rec.truth.size(); ++k) {
    if (rec.truth[k].time_s < 15.0) continue;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const auto& a = rec.truth[k - 1].legs[s];
      const auto& b = rec.truth[k].legs[s];
      ASSERT_TRUE(b.walking);
      if (b.heel_strike) {
        EXPECT_LT(b.phase, 0.01);
      } else {
        EXPECT_GT(b.phase, a.phase);
      }
      const double apart =
          std::fmod(rec.truth[k].legs[0].phase - rec.truth[k].legs[1].phase + 1.5, 1.0);
      EXPECT_NEAR(std::min(apart, 1.0 - apart), 0.0, 1e-9);
    }
  }
}

TEST(SimKinematics, CadenceGrowsWithSpeedAsConfigured) {
  double previous_hz = 0.0;
  for (double v : {0.6, 1.0, 1.2, 1.6}) {
    char text[128];
    std::snprintf(text, sizeof text, "walk duration_s=30 speed_m_s=%.2f", v);
    const auto rec = run(scenario_from(text), 200.0);
    const auto e = events(rec, 12.0);
    const auto& hs = e.heel_strike_s[index(Side::kRight)];
    ASSERT_GE(hs.size(), 8u);
    const double measured_hz = static_cast<double>(hs.size() - 1) / (hs.back() - hs.front());
    const double expected_hz = stride_frequency_hz(GaitConfig{}, Jet::constant(v)).value;
    EXPECT_NEAR(measured_hz, expected_hz, 0.005 * expected_hz) << v << " m/s";
    EXPECT_GT(measured_hz, previous_hz);
    previous_hz = measured_hz;
    // Speed truth (stride average) settles on the command.
    double mean_speed = 0.0;
    int n = 0;
    for (const auto& t : rec.truth) {
      if (t.time_s > 20.0) mean_speed += t.speed_m_s, ++n;
    }
    EXPECT_NEAR(mean_speed / n, v, 0.01 * v);
    // Stride length within the normal adult range.
    const double stride_m = v / measured_hz;
    EXPECT_GT(stride_m, 0.8);
    EXPECT_LT(stride_m, 1.7);
  }
}

TEST(SimKinematics, HipFlexionFollowsTheNormativeShape) {
  const auto rec = run(scenario_from("walk duration_s=20 speed_m_s=1.2"), 500.0);
  // Over one settled stride of the right leg: peak flexion late in swing, peak extension
  // near toe-off, magnitudes of the normative curve.
  double max_flex = -1e9, min_flex = 1e9, phase_at_max = 0, phase_at_min = 0;
  for (const auto& t : rec.truth) {
    if (t.time_s < 15.0) continue;
    const auto& leg = t.legs[index(Side::kRight)];
    const double f = rad_to_deg(leg.hip_flexion_rad);
    if (f > max_flex) max_flex = f, phase_at_max = leg.phase;
    if (f < min_flex) min_flex = f, phase_at_min = leg.phase;
  }
  EXPECT_GT(phase_at_max, 0.84);
  EXPECT_LT(phase_at_max, 0.92);
  EXPECT_GT(phase_at_min, 0.50);
  EXPECT_LT(phase_at_min, 0.60);
  EXPECT_NEAR(max_flex, 31.0, 2.5);
  EXPECT_GT(min_flex, -15.0);
  EXPECT_LT(min_flex, -9.0);
}

TEST(SimKinematics, HipAnglesAreTheIsbDecompositionOfTheSegmentOrientations) {
  const auto rec = run(scenario_from(kMixed), 200.0);
  double max_add = 0.0, max_rot = 0.0;
  for (const auto& t : rec.truth) {
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const bool left = s == index(Side::kLeft);
      const Vec3 angles = hip_angles_from(t.segments[index(DeviceId::kTorso)].segment_to_world,
                                          t.segments[index(thigh_of(static_cast<Side>(s)))].segment_to_world,
                                          left);
      EXPECT_NEAR(angles.x(), t.legs[s].hip_flexion_rad, 1e-9);
      EXPECT_NEAR(angles.y(), t.legs[s].hip_adduction_rad, 1e-9);
      EXPECT_NEAR(angles.z(), t.legs[s].hip_internal_rotation_rad, 1e-9);
      max_add = std::max(max_add, std::abs(t.legs[s].hip_adduction_rad));
      max_rot = std::max(max_rot, std::abs(t.legs[s].hip_internal_rotation_rad));
    }
  }
  EXPECT_GT(rad_to_deg(max_add), 3.0);
  EXPECT_LT(rad_to_deg(max_add), 10.0);
  EXPECT_GT(rad_to_deg(max_rot), 2.0);
  EXPECT_LT(rad_to_deg(max_rot), 8.0);
}

TEST(SimKinematics, HipFlexionIsPositiveWhenTheKneeGoesForward) {
  // REFERENCE.md §1: flexion turns the thigh's superior axis toward −x (knee forward).
  const auto rec = run(scenario_from("walk duration_s=6 speed_m_s=1.2"), 200.0);
  for (const auto& t : rec.truth) {
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const auto& leg = t.legs[s];
      if (std::abs(leg.hip_flexion_rad) < deg_to_rad(10.0)) continue;
      const Quat& torso = t.segments[index(DeviceId::kTorso)].segment_to_world;
      const Quat& thigh = t.segments[index(thigh_of(static_cast<Side>(s)))].segment_to_world;
      const Vec3 knee_dir_in_torso = (torso.conjugate() * thigh) * Vec3(0.0, -1.0, 0.0);
      EXPECT_EQ(knee_dir_in_torso.x() > 0.0, leg.hip_flexion_rad > 0.0);
    }
  }
}

TEST(SimKinematics, WeightShiftAdductsTheLoadedHipAndAbductsTheOther) {
  const auto rec = run(scenario_from("stand duration_s=3 weight_shift_m=0.05 weight_shift_period_s=6"),
                       200.0);
  const BodyTruth& t = rec.truth.back();  // 3 s into a 6 s period: shifted left, settled
  EXPECT_FALSE(t.walking);
  EXPECT_GT(t.legs[index(Side::kLeft)].hip_adduction_rad, deg_to_rad(2.5));
  EXPECT_LT(t.legs[index(Side::kRight)].hip_adduction_rad, -deg_to_rad(2.5));
}

TEST(SimKinematics, StopAndStartGiveWalkingFlagsAndNoStrikesWhileStanding) {
  const auto rec = run(scenario_from("walk duration_s=10 speed_m_s=1.2\nstop duration_s=6\n"
                                     "walk duration_s=10 speed_m_s=1.2"),
                       200.0);
  int strikes_standing = 0;
  bool walked_again = false;
  for (const auto& t : rec.truth) {
    if (t.time_s > 13.0 && t.time_s < 16.0) {
      EXPECT_FALSE(t.walking);
      strikes_standing += t.legs[0].heel_strike + t.legs[1].heel_strike;
      EXPECT_LT(t.speed_m_s, 0.05);
    }
    if (t.time_s > 20.0) walked_again = walked_again || t.walking;
  }
  EXPECT_EQ(strikes_standing, 0);
  EXPECT_TRUE(walked_again);
}

TEST(SimKinematics, TurningChangesHeadingAtTheCommandedRate) {
  const auto rec = run(scenario_from("walk duration_s=5 speed_m_s=1.2\n"
                                     "turn duration_s=10 speed_m_s=1.2 turn_deg_s=30"),
                       200.0);
  const auto& end = rec.truth.back();
  // 10 s at 30 °/s after a ~1 s onset transient.
  EXPECT_NEAR(rad_to_deg(end.heading_rad), 300.0, 30.0);
  EXPECT_GT(rad_to_deg(end.heading_rad), 250.0);
}

TEST(SimKinematics, HipPlantTracksTheIntentionWithoutTorqueAndYieldsToTorque) {
  WearerConfig config;
  config.hip_plant.enabled = true;
  const Scenario s = scenario_from("stand duration_s=1\nwalk duration_s=10 speed_m_s=1.2");
  Wearer free(config, 1), pushed(config, 1);
  double max_free = 0.0, mean_push = 0.0;
  int n = 0;
  for (int k = 0; k < 5500; ++k) {
    const auto cmd = command_at(s, k * 0.002);
    free.step(0.002, cmd);
    pushed.step(0.002, cmd, {5.0, 5.0});
    for (std::size_t side = 0; side < kSideCount; ++side) {
      const auto& a = free.truth().legs[side];
      max_free = std::max(max_free, std::abs(a.hip_flexion_rad - a.intended_hip_flexion_rad));
      if (k > 1000) {
        const auto& b = pushed.truth().legs[side];
        mean_push += b.hip_flexion_rad - b.intended_hip_flexion_rad;
        ++n;
      }
    }
  }
  EXPECT_LT(rad_to_deg(max_free), 0.05);
  // 5 Nm against 150 Nm/rad ≈ 1.9° more flexion.
  EXPECT_NEAR(rad_to_deg(mean_push / n), rad_to_deg(5.0 / 150.0), 0.3);
}

TEST(SimKinematics, StateRestoreContinuesIdentically) {
  const Scenario s = scenario_from(kMixed);
  Wearer a(WearerConfig{}, 9);
  for (int k = 0; k < 4000; ++k) a.step(0.002, command_at(s, k * 0.002));
  Wearer b(WearerConfig{}, 9);
  b.set_state(a.state());
  for (int k = 4000; k < 6000; ++k) {
    a.step(0.002, command_at(s, k * 0.002));
    b.step(0.002, command_at(s, k * 0.002));
  }
  EXPECT_EQ(a.truth().legs[0].hip_flexion_rad, b.truth().legs[0].hip_flexion_rad);
  EXPECT_EQ(a.truth().segments[2].specific_force_m_s2, b.truth().segments[2].specific_force_m_s2);
}

}  // namespace
}  // namespace hesa::sim

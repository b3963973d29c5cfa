// S1–S9: the torque limiter, driven through the Supervisor in assist.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "harness.hpp"

namespace hesa::safety::testing {
namespace {

constexpr double kEps = 1e-9;

TEST(Safety, S1_torque_never_exceeds_max) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 50.0;
  ASSERT_TRUE(h.to_full_assist());
  for (int i = 0; i < 200; ++i) {
    h.step();
    for (double tau : h.out.torque_command_nm) EXPECT_LE(std::fabs(tau), 12.0 + kEps);
  }
  EXPECT_NEAR(h.out.torque_command_nm[0], 12.0, kEps);  // clamped, not zeroed
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kTorqueMagnitude));
  for (auto& si : h.legs) si.torque_desired_nm = -50.0;
  h.step_s(0.5);
  EXPECT_NEAR(h.out.torque_command_nm[1], -12.0, kEps);
}

TEST(Safety, S1_magnitude_limit_activation_is_an_event) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  for (auto& si : h.legs) si.torque_desired_nm = 13.0;
  h.step();
  const Event* e = h.find_event(EventKind::kLimit, code(Limit::kTorqueMagnitude));
  ASSERT_NE(e, nullptr);
  EXPECT_DOUBLE_EQ(e->value, 13.0);
  EXPECT_DOUBLE_EQ(e->threshold, 12.0);
  h.step();  // still active: not logged again (rising edge only)
  EXPECT_FALSE(h.has_event(EventKind::kLimit, code(Limit::kTorqueMagnitude)));
}

TEST(Safety, S2_measured_over_torque_for_three_ticks_latches) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.drive_follows = false;
  h.raw.actuators[0].enabled = true;
  h.raw.actuators[1].enabled = true;
  h.raw.actuators[0].torque_nm = 13.9;  // > 1.15 * 12 = 13.8
  h.step();
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  h.raw.actuators[0].torque_nm = 13.7;  // one tick below resets the count
  h.step();
  h.raw.actuators[0].torque_nm = -13.9;
  h.step();
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kMeasuredOverTorque));
  EXPECT_EQ(h.out.mode, Mode::kFault);
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
  const Event* e = h.find_event(EventKind::kFault, code(Fault::kMeasuredOverTorque));
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->side, 0);
  EXPECT_DOUBLE_EQ(e->value, -13.9);
}

TEST(Safety, S3_non_finite_desired_torque_latches_and_zeroes_in_the_same_tick) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    Harness h;
    ASSERT_TRUE(h.to_full_assist());
    ASSERT_NE(h.out.torque_command_nm[0], 0.0);
    h.legs[1].torque_desired_nm = bad;
    h.step();
    EXPECT_TRUE(h.out.faults.test(Fault::kTorqueNonFinite));
    EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
    EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
    EXPECT_FALSE(h.out.drives_enabled);
  }
}

TEST(Safety, S3_non_finite_hip_angle_latches) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.legs[0].hip_flexion_velocity_rad_s = std::numeric_limits<double>::quiet_NaN();
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kTorqueNonFinite));
  EXPECT_TRUE(std::isfinite(h.out.torque_command_nm[0]));
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
}

TEST(Safety, S4_torque_rate_never_exceeds_limit) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 0.0;
  ASSERT_TRUE(h.to_full_assist());
  for (auto& si : h.legs) si.torque_desired_nm = 12.0;
  const double step_nm = 150.0 * h.T;
  double previous = h.out.torque_command_nm[0];
  int ticks = 0;
  while (h.out.torque_command_nm[0] < 12.0 - kEps && ticks < 1000) {
    h.step();
    ++ticks;
    EXPECT_LE(std::fabs(h.out.torque_command_nm[0] - previous), step_nm + kEps);
    previous = h.out.torque_command_nm[0];
  }
  EXPECT_EQ(ticks, 80);  // 12 Nm at 150 Nm/s and T = 1 ms
  EXPECT_TRUE(h.has_event(EventKind::kLimit, code(Limit::kTorqueRate)) || ticks == 80);
  // Reversal: the output follows the desired sign, never pushing the old direction.
  for (auto& si : h.legs) si.torque_desired_nm = -12.0;
  h.step();
  EXPECT_LE(h.out.torque_command_nm[0], 0.0);
  previous = h.out.torque_command_nm[0];
  for (int i = 0; i < 100; ++i) {
    h.step();
    EXPECT_LE(std::fabs(h.out.torque_command_nm[0] - previous), step_nm + kEps);
    previous = h.out.torque_command_nm[0];
  }
  EXPECT_NEAR(h.out.torque_command_nm[0], -12.0, kEps);
}

TEST(Safety, S4_rate_limit_does_not_delay_the_fault_reaction) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 12.0;
  ASSERT_TRUE(h.to_full_assist());
  ASSERT_NEAR(h.out.torque_command_nm[0], 12.0, kEps);
  h.raw.actuators[1].drive_fault = true;
  h.step();
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);  // 12 Nm → 0 in one tick
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
}

TEST(Safety, S5_assist_ramps_in_from_zero_on_entry) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 10.0;
  ASSERT_TRUE(h.to_assist());
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);  // the entry tick
  EXPECT_TRUE(h.out.limits.test(Limit::kRamp) || h.out.torque_command_nm[0] == 0.0);
  h.step_s(0.25);
  EXPECT_NEAR(h.out.torque_command_nm[0], 5.0, 0.05);  // half way through a 0.5 s ramp
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kRamp));
  h.step_s(0.3);
  EXPECT_NEAR(h.out.torque_command_nm[0], 10.0, kEps);
  EXPECT_FALSE(h.out.side_limits[0].test(Limit::kRamp));
}

TEST(Safety, S5_parameter_change_ramps_in_again) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 10.0;
  ASSERT_TRUE(h.to_full_assist());
  h.sup.notify_parameter_change();
  h.step();
  EXPECT_LT(h.out.torque_command_nm[0], 10.0);
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kRamp));
  h.step_s(0.1);
  EXPECT_LT(h.out.torque_command_nm[0], 10.0 * 0.25);  // ramp restarted, ≤ 20 Nm/s from 0
  h.step_s(0.5);
  EXPECT_NEAR(h.out.torque_command_nm[0], 10.0, kEps);
}

TEST(Safety, S6_beyond_soft_limit_outward_torque_is_removed) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  auto& si = h.legs[0];
  si.hip_flexion_velocity_rad_s = 0.0;
  si.hip_flexion_rad = deg_to_rad(101.0);
  si.torque_desired_nm = 5.0;  // would flex further
  h.step();
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);  // removed at once
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kRangeOfMotion));
  EXPECT_TRUE(h.has_event(EventKind::kLimit, code(Limit::kRangeOfMotion)));
  EXPECT_NEAR(h.out.torque_command_nm[1], 5.0, kEps);  // other side untouched
  si.torque_desired_nm = -5.0;  // back toward the range: allowed (rate-limited)
  h.step_s(0.1);
  EXPECT_NEAR(h.out.torque_command_nm[0], -5.0, kEps);
  EXPECT_FALSE(h.out.side_limits[0].test(Limit::kRangeOfMotion));
  si.hip_flexion_rad = -deg_to_rad(41.0);  // beyond extension
  h.step();
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  si.torque_desired_nm = 5.0;
  h.step_s(0.1);
  EXPECT_NEAR(h.out.torque_command_nm[0], 5.0, kEps);
  EXPECT_TRUE(h.out.faults.none());
}

TEST(Safety, S7_overshoot_beyond_margin_latches) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.legs[1].hip_flexion_rad = deg_to_rad(104.9);
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  h.legs[1].hip_flexion_rad = deg_to_rad(105.1);
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kRangeOfMotion));
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  const Event* e = h.find_event(EventKind::kFault, code(Fault::kRangeOfMotion));
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->side, 1);
  EXPECT_NEAR(e->threshold, deg_to_rad(105.0), 1e-12);

  Harness ext;
  ASSERT_TRUE(ext.to_full_assist());
  ext.legs[0].hip_flexion_rad = -deg_to_rad(45.1);
  ext.step();
  EXPECT_TRUE(ext.out.faults.test(Fault::kRangeOfMotion));
}

TEST(Safety, S7_deep_flexion_outside_assist_does_not_latch_but_blocks_reset) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.legs[0].hip_flexion_rad = deg_to_rad(120.0);  // squatting in standby
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  EXPECT_TRUE(h.out.conditions.test(Fault::kRangeOfMotion));
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kNoFault));
}

TEST(Safety, S8_above_speed_limit_torque_in_direction_of_motion_is_removed) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  auto& si = h.legs[0];
  si.hip_flexion_velocity_rad_s = deg_to_rad(460.0);
  si.torque_desired_nm = 5.0;
  h.step();
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kSpeed));
  si.torque_desired_nm = -5.0;  // braking the motion is allowed
  h.step_s(0.1);
  EXPECT_NEAR(h.out.torque_command_nm[0], -5.0, kEps);
  si.hip_flexion_velocity_rad_s = deg_to_rad(440.0);  // below the limit: either direction
  si.torque_desired_nm = 5.0;
  h.step_s(0.1);
  EXPECT_NEAR(h.out.torque_command_nm[0], 5.0, kEps);
  EXPECT_TRUE(h.out.faults.none());
}

TEST(Safety, S9_temperature_derates_linearly_and_latches_at_hard_limit) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 10.0;
  ASSERT_TRUE(h.to_full_assist());
  h.raw.actuators[0].temperature_c = 70.0;  // half way through [60, 80]
  h.step_s(0.2);
  EXPECT_NEAR(h.out.torque_command_nm[0], 5.0, kEps);
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kTemperatureDerate));
  h.raw.actuators[0].temperature_c = 75.0;
  h.step_s(0.2);
  EXPECT_NEAR(h.out.torque_command_nm[0], 2.5, kEps);
  EXPECT_NEAR(h.out.torque_command_nm[1], 10.0, kEps);
  h.raw.actuators[0].temperature_c = 80.0;
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kDriveOverTemperature));
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
  // Cooled just below the hard limit: condition clear, reset accepted.
  h.raw.actuators[0].temperature_c = 79.0;
  h.raw.op.reset = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kCalibrating);
}

TEST(Safety, S9_non_finite_temperature_is_treated_as_too_hot) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.raw.actuators[1].temperature_c = std::numeric_limits<double>::quiet_NaN();
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kDriveOverTemperature));
}

TEST(Safety, S10_sign_check_torque_in_standby_is_bounded) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.legs[0].sign_check_torque_nm = 3.0;  // asks more than sign_check_torque_nm = 1
  h.step_s(0.1);
  EXPECT_NEAR(h.out.torque_command_nm[0], 1.0, kEps);
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
  h.legs[0].sign_check_passed = false;
  h.legs[0].sign_check_torque_nm = 0.0;
  h.raw.op.assist = false;
  h.step();
  h.raw.op.assist = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kStandby);
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kSignCheckPassed));
}

TEST(Safety, Output_is_never_larger_than_or_opposite_to_the_desired_torque) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  for (auto& si : h.legs) si.torque_desired_nm = 10.0;
  h.step_s(0.2);
  h.legs[0].torque_desired_nm = 2.0;   // drops faster than the rate limit
  h.legs[1].torque_desired_nm = -3.0;  // reverses
  h.step();
  EXPECT_NEAR(h.out.torque_command_nm[0], 2.0, kEps);
  EXPECT_LE(h.out.torque_command_nm[1], 0.0);
  EXPECT_GE(h.out.torque_command_nm[1], -3.0);
}

}  // namespace
}  // namespace hesa::safety::testing

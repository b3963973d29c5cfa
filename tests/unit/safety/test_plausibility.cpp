// S19–S27: sensor and estimation plausibility.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "harness.hpp"

namespace hesa::safety::testing {
namespace {

TEST(Safety, S19_backward_timestamp_marks_sample_invalid_and_latches) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.stamp_offset_ns[1] = -2'000'000;  // this sample is 1 ms older than the previous one
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kBadTimestamp));
  const Event* e = h.find_event(EventKind::kFault, code(Fault::kBadTimestamp));
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->device, 1);
  EXPECT_NEAR(e->value, -0.001, 1e-12);
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_EQ(h.sup.state().devices[1].invalid_stamps_total, 1u);
}

TEST(Safety, S19_forward_jump_above_limit_marks_sample_invalid) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.stamp_offset_ns[0] = 999'000'000;  // +0.999 s + T = 1.000 s step: still valid
  h.step();
  EXPECT_FALSE(h.out.faults.test(Fault::kBadTimestamp));
  Harness g;
  ASSERT_TRUE(g.to_standby());
  g.stamp_offset_ns[0] = 1'000'000'000;  // 1.001 s step
  g.step();
  EXPECT_TRUE(g.out.faults.test(Fault::kBadTimestamp));
  EXPECT_EQ(g.out.mode, Mode::kFault);
}

TEST(Safety, S20_sequence_gap_above_burst_limit_latches) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.seq_skip[2] = 3;  // 3 lost in a row: counted, allowed
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  EXPECT_EQ(h.sup.state().devices[2].lost_samples_total, 3u);
  h.seq_skip[2] = 4;
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kSampleLoss));
  const Event* e = h.find_event(EventKind::kFault, code(Fault::kSampleLoss));
  ASSERT_NE(e, nullptr);
  EXPECT_DOUBLE_EQ(e->value, 4.0);
  EXPECT_DOUBLE_EQ(e->threshold, 3.0);
}

TEST(Safety, S20_sequence_wrap_is_not_a_gap) {
  Harness h;
  h.seq[0] = 65530;
  ASSERT_TRUE(h.to_full_assist());  // passes 65535 → 0 on the way
  EXPECT_TRUE(h.out.faults.none());
  EXPECT_EQ(h.sup.state().devices[0].lost_samples_total, 0u);
}

TEST(Safety, S21_stuck_sensor_marks_device_stale) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.freeze[0] = true;  // the last sample's raw values repeat from now on
  h.steps(98);         // that sample + 98 repeats = 99 identical samples
  EXPECT_TRUE(h.out.faults.none());
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kImuStale));
  const Event* e = h.find_event(EventKind::kFault, code(Fault::kImuStale));
  ASSERT_NE(e, nullptr);
  EXPECT_DOUBLE_EQ(e->value, 100.0);
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
}

TEST(Safety, S21_one_changing_axis_is_not_stuck) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.freeze[0] = true;
  for (int i = 0; i < 300; ++i) {
    h.raw.devices[0].samples[0].chip2.gyro[2] = 0.001 * (i % 2);
    h.step();
  }
  EXPECT_TRUE(h.out.faults.none());
}

TEST(Safety, S21_non_finite_sample_value_marks_device_stale) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.freeze[1] = true;
  h.raw.devices[1].samples[0].chip1.gyro[0] = std::numeric_limits<double>::quiet_NaN();
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kImuStale));
}

TEST(Safety, S22_saturation_share_above_limit_degrades_and_blocks_assist) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.step_s(1.0);
  for (int i = 0; i < 2000; ++i) {  // 40 % of samples saturated: fine
    h.in.devices[1].saturated_samples = (i % 5 < 2) ? 1 : 0;
    h.step();
  }
  EXPECT_TRUE(h.out.faults.none());
  int ticks = 0;
  while (h.out.faults.none() && ticks < 2000) {  // 100 %: degraded once above 50 % of 1 s
    h.in.devices[1].saturated_samples = 1;
    h.step();
    ++ticks;
  }
  EXPECT_TRUE(h.out.faults.test(Fault::kImuSaturated));
  EXPECT_GT(ticks, 100);
  EXPECT_LT(ticks, 1100);
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kDevicesConsistent));
}

TEST(Safety, S23_sustained_chip_disagreement_faults_transient_warns) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.in.devices[0].chip_disagreement_accel_m_s2 = 2.5;
  h.step();
  EXPECT_TRUE(h.out.limits.test(Limit::kChipDisagreementWarning));
  EXPECT_TRUE(h.has_event(EventKind::kLimit, code(Limit::kChipDisagreementWarning)));
  h.steps(48);  // 49 ms
  EXPECT_TRUE(h.out.faults.none());
  h.in.devices[0].chip_disagreement_accel_m_s2 = 0.5;  // agreement resets the timer
  h.step();
  h.in.devices[0].chip_disagreement_gyro_rad_s = deg_to_rad(21.0);
  h.steps(49);
  EXPECT_TRUE(h.out.faults.none());
  h.step();  // the 50th tick = 50 ms
  EXPECT_TRUE(h.out.faults.test(Fault::kChipDisagreement));
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
}

// A stream at the tick rate whose jitter leaves some ticks without a sample (the torso's, in the
// simulator): the Cycle reports no disagreement on an empty tick, which must not restart the
// 50 ms timer.
TEST(Safety, S23_disagreement_of_a_stream_with_empty_ticks_still_faults) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  int ticks = 0;
  while (!h.out.faults.test(Fault::kChipDisagreement) && ticks < 200) {
    const bool sample = ticks % 3 != 2;
    h.stream[0] = sample;
    h.in.devices[0].chip_disagreement_accel_m_s2 = sample ? 2.5 : 0.0;
    h.step();
    ++ticks;
  }
  EXPECT_TRUE(h.out.faults.test(Fault::kChipDisagreement));
  EXPECT_EQ(ticks, 50);  // 50 ms at T = 1 ms, empty ticks included
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
}

TEST(Safety, S23_non_finite_disagreement_counts_as_disagreeing) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.in.devices[2].chip_disagreement_gyro_rad_s = std::numeric_limits<double>::quiet_NaN();
  h.steps(50);
  EXPECT_TRUE(h.out.faults.test(Fault::kChipDisagreement));
}

TEST(Safety, S24_quaternion_norm_error_or_non_finite_orientation_faults) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.in.devices[0].orientation_wxyz = {1.009, 0.0, 0.0, 0.0};
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  h.in.devices[0].orientation_wxyz = {1.011, 0.0, 0.0, 0.0};
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kOrientationInvalid));

  Harness g;
  ASSERT_TRUE(g.to_standby());
  g.in.devices[2].orientation_wxyz = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0};
  g.step();
  EXPECT_TRUE(g.out.faults.test(Fault::kOrientationInvalid));

  Harness k;
  ASSERT_TRUE(k.to_standby());
  k.in.devices[1].orientation_plausible = false;  // estimator's gravity check
  k.step();
  EXPECT_TRUE(k.out.faults.test(Fault::kOrientationInvalid));
}

TEST(Safety, S24_invalid_hip_angles_while_assisting_fault) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.legs[1].angles_valid = false;
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kOrientationInvalid));
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
}

// Makes exactly one pre-assist check fail and expects assist to be refused naming it.
void expect_refused_naming(PreAssistCheck check, void (*spoil)(Harness&)) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  spoil(h);
  h.step();
  h.raw.op.assist = false;
  h.step();
  h.raw.op.assist = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kStandby) << pre_assist_check_name(check);
  EXPECT_TRUE(h.out.pre_assist_failures.test(check)) << pre_assist_check_name(check);
  const Event* e = h.find_event(EventKind::kRefused, code(Mode::kStandby, Mode::kAssist));
  ASSERT_NE(e, nullptr) << pre_assist_check_name(check);
  EXPECT_NE(static_cast<std::uint32_t>(e->value) & static_cast<std::uint32_t>(check), 0u);
}

TEST(Safety, S25_pre_assist_checks_are_reported_by_name) {
  expect_refused_naming(PreAssistCheck::kDevicesConsistent,
                        [](Harness& h) { h.in.devices[0].chip_disagreement_accel_m_s2 = 3.0; });
  expect_refused_naming(PreAssistCheck::kCalibrationDone, [](Harness& h) {
    h.in.calibration_done = false;
    h.ticks_calibrating = -1000000;
  });
  expect_refused_naming(PreAssistCheck::kDrivesEnabled, [](Harness& h) {
    h.drive_follows = false;
    h.raw.actuators[1].enabled = false;
  });
  expect_refused_naming(PreAssistCheck::kDrivesNoFault,
                        [](Harness& h) { h.raw.bus = BusState::kPassive; });
  expect_refused_naming(PreAssistCheck::kSignCheckPassed,
                        [](Harness& h) { h.legs[0].sign_check_passed = false; });
  expect_refused_naming(PreAssistCheck::kAnglesValid,
                        [](Harness& h) { h.legs[1].angles_valid = false; });
  expect_refused_naming(PreAssistCheck::kOperatorLink,
                        [](Harness& h) { h.raw.op.link_alive = false; });
  expect_refused_naming(PreAssistCheck::kTrunkUpright,
                        [](Harness& h) { h.in.trunk_valid = false; });
  for (std::size_t i = 0; i < kPreAssistCheckCount; ++i) {
    EXPECT_FALSE(pre_assist_check_name(static_cast<PreAssistCheck>(1u << i)).empty());
  }
}

TEST(Safety, S25_a_drive_that_never_replied_fails_devices_fresh) {
  Harness h;
  h.drive_replies[0] = false;  // never armed: no S12 fault, but never fresh either
  ASSERT_TRUE(h.to_standby());
  h.raw.op.assist = false;
  h.step();
  h.raw.op.assist = true;
  h.step_s(0.1);
  EXPECT_EQ(h.out.mode, Mode::kStandby);
  EXPECT_TRUE(h.out.faults.none());
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kDevicesFresh));
}

TEST(Safety, S25_all_checks_pass_in_nominal_standby) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.step();
  EXPECT_TRUE(h.out.pre_assist_failures.none());
}

TEST(Safety, S25_config_invalid_is_a_named_failure_and_a_permanent_fault) {
  SafetyConfig bad = default_config();
  bad.torque_max_nm = 100.0;  // above the schema's 60 Nm
  Harness h(bad);
  EXPECT_FALSE(h.sup.config_valid());
  EXPECT_NE(h.sup.config_problem().find("torque_max_nm"), std::string::npos);
  h.steps(10);
  EXPECT_TRUE(h.out.faults.test(Fault::kConfigInvalid));
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kConfigValid));
  h.raw.op.reset = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kFault);
  SafetyConfig unordered = default_config();
  unordered.drive_temperature_derate_start_c = 90.0;  // above the 80 °C limit
  EXPECT_NE(validate(unordered).find("drive_temperature_derate_start_c"), std::string::npos);
  EXPECT_EQ(validate(default_config()), "");
  Supervisor slow(default_config(), 0.05);  // T above the 20 ms stream timeout
  EXPECT_FALSE(slow.config_valid());
}

TEST(Safety, S26_no_assist_without_confident_walking) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 8.0;
  ASSERT_TRUE(h.to_full_assist());
  ASSERT_NEAR(h.out.torque_command_nm[0], 8.0, 1e-9);
  h.legs[0].phase_confidence = 0.4;
  h.step();
  EXPECT_TRUE(h.out.side_limits[0].test(Limit::kNotWalking));
  EXPECT_TRUE(h.has_event(EventKind::kLimit, code(Limit::kNotWalking)));
  h.step_s(0.06);  // decays at the rate limit: 8 Nm in 53 ms
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  EXPECT_NEAR(h.out.torque_command_nm[1], 8.0, 1e-9);
  // Implausible stride period (1.4 × the running estimate).
  h.legs[1].stride_period_s = 1.4;
  h.step_s(0.06);
  EXPECT_EQ(h.out.torque_command_nm[1], 0.0);
  // Walking again: ramps in from zero, no jump.
  h.legs[0].phase_confidence = 0.9;
  h.legs[1].stride_period_s = 1.25;
  h.step();
  EXPECT_LT(h.out.torque_command_nm[0], 0.1);
  h.step_s(0.6);
  EXPECT_NEAR(h.out.torque_command_nm[1], 8.0, 1e-9);
  EXPECT_EQ(h.out.mode, Mode::kAssist);
  EXPECT_TRUE(h.out.faults.none());
}

TEST(Safety, S26_sixty_seconds_of_standing_and_weight_shifting_produce_no_assist_pulse) {
  Harness h;
  ASSERT_TRUE(h.to_assist());
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> torque(-12.0, 12.0);
  std::uniform_real_distribution<double> angle(-0.15, 0.15);
  std::uniform_real_distribution<double> confidence(0.0, 1.0);
  int pulses = 0;
  for (int i = 0; i < 60000; ++i) {
    for (auto& si : h.legs) {
      si.walking = false;  // the gait detector says standing; its confidence flickers
      si.phase_confidence = confidence(rng);
      si.hip_flexion_rad = angle(rng);
      si.torque_desired_nm = torque(rng);  // whatever the strategy would want
    }
    h.step();
    for (double tau : h.out.torque_command_nm) pulses += tau != 0.0 ? 1 : 0;
  }
  EXPECT_EQ(pulses, 0);
  EXPECT_EQ(h.out.mode, Mode::kAssist);
}

TEST(Safety, S27_trunk_rate_or_tilt_beyond_threshold_stops_assistance) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.in.trunk_rate_rad_s = deg_to_rad(46.0);
  h.in.trunk_tilt_rad = deg_to_rad(24.0);
  h.step();
  EXPECT_TRUE(h.out.faults.none());
  h.in.trunk_rate_rad_s = deg_to_rad(48.0);
  h.step();
  EXPECT_TRUE(h.out.faults.test(Fault::kTrunkAbnormal));
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);

  Harness g;
  ASSERT_TRUE(g.to_full_assist());
  g.in.trunk_tilt_rad = -deg_to_rad(26.0);
  g.step();
  EXPECT_TRUE(g.out.faults.test(Fault::kTrunkAbnormal));
  // Trunk figures invalid while assisting: the fall detector is blind, assistance winds down.
  Harness blind;
  ASSERT_TRUE(blind.to_full_assist());
  ASSERT_GT(blind.out.torque_command_nm[0], 0.0);
  blind.in.trunk_valid = false;
  blind.step();
  EXPECT_TRUE(blind.out.side_limits[0].test(Limit::kNotWalking));
  blind.step_s(0.05);
  EXPECT_EQ(blind.out.torque_command_nm[0], 0.0);
  EXPECT_EQ(blind.out.torque_command_nm[1], 0.0);
  // Outside assist bending over is no fault, but assist cannot start.
  Harness k;
  ASSERT_TRUE(k.to_standby());
  k.in.trunk_tilt_rad = deg_to_rad(40.0);
  k.step();
  EXPECT_TRUE(k.out.faults.none());
  EXPECT_TRUE(k.out.pre_assist_failures.test(PreAssistCheck::kTrunkUpright));
}

}  // namespace
}  // namespace hesa::safety::testing

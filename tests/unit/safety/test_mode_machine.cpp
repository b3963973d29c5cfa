// S14 and the mode machine: every legal transition reached, every illegal request refused and
// logged (EventKind::kRefused); S31 event contents; state()/set_state() split.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "harness.hpp"

namespace hesa::safety::testing {
namespace {

TEST(ModeMachine, table_matches_the_documented_transitions) {
  const std::set<std::pair<Mode, Mode>> legal = {
      {Mode::kBoot, Mode::kCalibrating},    {Mode::kCalibrating, Mode::kStandby},
      {Mode::kStandby, Mode::kAssist},      {Mode::kAssist, Mode::kStandby},
      {Mode::kStandby, Mode::kCalibrating}, {Mode::kFault, Mode::kCalibrating},
      {Mode::kBoot, Mode::kFault},          {Mode::kCalibrating, Mode::kFault},
      {Mode::kStandby, Mode::kFault},       {Mode::kAssist, Mode::kFault}};
  for (std::size_t a = 0; a < kModeCount; ++a) {
    for (std::size_t b = 0; b < kModeCount; ++b) {
      const auto from = static_cast<Mode>(a);
      const auto to = static_cast<Mode>(b);
      EXPECT_EQ(is_legal_transition(from, to), legal.count({from, to}) == 1)
          << mode_name(from) << " -> " << mode_name(to);
    }
  }
}

TEST(ModeMachine, every_legal_transition_is_reached_and_logged) {
  Harness h;
  std::set<std::uint64_t> seen;
  auto record = [&] {
    for (std::size_t i = 0; i < h.out.event_count; ++i) {
      const Event& e = h.out.events[i];
      if (e.kind == EventKind::kModeChange) {
        seen.insert(e.code);
        EXPECT_EQ(e.tick, h.tick - 1);
        EXPECT_EQ(e.stamp_ns, h.now_ns);
        EXPECT_TRUE(
            is_legal_transition(static_cast<Mode>(e.code >> 8), static_cast<Mode>(e.code & 0xff)));
      }
    }
  };
  auto run = [&](int n) {
    for (int i = 0; i < n; ++i) {
      h.step();
      record();
    }
  };
  // boot → fault (e-stop while booting), fault → calibrating.
  h.raw.op.emergency_stop = true;
  run(1);
  h.raw.op.emergency_stop = false;
  h.raw.op.reset = true;
  run(1);
  h.raw.op.reset = false;
  ASSERT_EQ(h.out.mode, Mode::kCalibrating);
  // calibrating → fault → calibrating → standby.
  h.raw.op.emergency_stop = true;
  run(1);
  h.raw.op.emergency_stop = false;
  h.raw.op.reset = true;
  run(1);
  h.raw.op.reset = false;
  run(20);
  ASSERT_EQ(h.out.mode, Mode::kStandby);
  // standby → calibrating → standby.
  h.raw.op.calibrate = true;
  run(1);
  h.raw.op.calibrate = false;
  EXPECT_EQ(h.out.mode, Mode::kCalibrating);
  run(20);
  ASSERT_EQ(h.out.mode, Mode::kStandby);
  // standby → assist → standby (operator release; winds down to zero first).
  h.raw.op.assist = true;
  run(1);
  ASSERT_EQ(h.out.mode, Mode::kAssist);
  run(600);
  ASSERT_GT(h.out.torque_command_nm[0], 4.9);
  h.raw.op.assist = false;
  run(1);
  EXPECT_EQ(h.out.mode, Mode::kAssist);  // still winding down, torque falling
  EXPECT_LT(h.out.torque_command_nm[0], 5.0);
  run(40);
  ASSERT_EQ(h.out.mode, Mode::kStandby);
  EXPECT_EQ(h.out.torque_command_nm[0], 0.0);
  // standby → fault, then standby → assist → fault.
  h.raw.op.emergency_stop = true;
  run(1);
  h.raw.op.emergency_stop = false;
  h.raw.op.reset = true;
  run(1);
  h.raw.op.reset = false;
  run(20);
  h.raw.op.assist = true;
  run(2);
  ASSERT_EQ(h.out.mode, Mode::kAssist);
  h.raw.op.emergency_stop = true;
  run(1);
  // boot → calibrating, on a second supervisor.
  Harness g;
  g.step();
  EXPECT_TRUE(g.has_event(EventKind::kModeChange, code(Mode::kBoot, Mode::kCalibrating)));
  seen.insert(code(Mode::kBoot, Mode::kCalibrating));
  for (std::size_t a = 0; a < kModeCount; ++a) {
    for (std::size_t b = 0; b < kModeCount; ++b) {
      if (is_legal_transition(static_cast<Mode>(a), static_cast<Mode>(b))) {
        EXPECT_EQ(seen.count(code(static_cast<Mode>(a), static_cast<Mode>(b))), 1u)
            << mode_name(static_cast<Mode>(a)) << " -> " << mode_name(static_cast<Mode>(b));
      }
    }
  }
  EXPECT_EQ(seen.size(), 10u);
}

TEST(ModeMachine, illegal_requests_are_refused_and_logged) {
  // assist from boot.
  Harness h;
  h.stream[1] = false;
  h.raw.op.assist = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kBoot);
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kBoot, Mode::kAssist)));
  // calibrate in boot before the devices stream.
  h.raw.op.calibrate = true;
  h.step();
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kBoot, Mode::kCalibrating)));
  h.raw.op.calibrate = false;
  // assist from calibrating (held level does not sneak in later either).
  h.stream[1] = true;
  h.raw.op.assist = false;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kCalibrating);
  h.raw.op.assist = true;
  h.step();
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kCalibrating, Mode::kAssist)));
  h.steps(20);
  ASSERT_EQ(h.out.mode, Mode::kStandby);
  h.steps(5);
  EXPECT_EQ(h.out.mode, Mode::kStandby);  // a refused request needs a new press
  h.raw.op.assist = false;
  h.step();
  // reset outside fault: nothing to reset.
  h.raw.op.reset = true;
  h.step();
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kStandby, Mode::kCalibrating)));
  h.raw.op.reset = false;
  // calibrate from assist.
  h.raw.op.assist = true;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kAssist);
  h.raw.op.calibrate = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kAssist);
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kAssist, Mode::kCalibrating)));
  h.raw.op.calibrate = false;
  // assist and calibrate from fault.
  h.raw.op.emergency_stop = true;
  h.step();
  h.raw.op.emergency_stop = false;
  h.raw.op.assist = false;
  h.step();
  h.raw.op.assist = true;
  h.raw.op.calibrate = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kFault);
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kFault, Mode::kAssist)));
  EXPECT_TRUE(h.has_event(EventKind::kRefused, code(Mode::kFault, Mode::kCalibrating)));
}

TEST(Safety, S14_no_automatic_restart_after_a_fault) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.stream[0] = false;
  h.steps(25);
  ASSERT_EQ(h.out.mode, Mode::kFault);
  h.stream[0] = true;  // the condition clears by itself
  h.step_s(2.0);
  EXPECT_EQ(h.out.mode, Mode::kFault);  // latched: no reset, no restart
  EXPECT_TRUE(h.out.faults.test(Fault::kImuStale));
  EXPECT_TRUE(h.out.conditions.none());
  // Reset held from before is a level, not an edge: a new press is needed.
  h.raw.op.reset = true;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kCalibrating);  // explicit reset → standing calibration again
  EXPECT_TRUE(h.out.faults.none());
  EXPECT_FALSE(h.out.drives_enabled);
  h.steps(5);
  EXPECT_EQ(h.out.mode, Mode::kCalibrating);
  h.steps(20);
  ASSERT_EQ(h.out.mode, Mode::kStandby);
  h.step_s(0.5);
  EXPECT_EQ(h.out.mode, Mode::kStandby);  // assist was held throughout: needs a new press
  h.raw.op.assist = false;
  h.step();
  h.raw.op.assist = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kAssist);
}

TEST(Safety, S14_reset_refused_while_a_condition_is_present) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.raw.actuators[0].drive_fault = true;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kFault);
  h.raw.op.reset = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kFault);
  const Event* e = h.find_event(EventKind::kRefused, code(Mode::kFault, Mode::kCalibrating));
  ASSERT_NE(e, nullptr);
  EXPECT_DOUBLE_EQ(e->value, static_cast<double>(code(Fault::kDriveFault)));  // what blocks it
  h.raw.op.reset = false;
  h.raw.actuators[0].drive_fault = false;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kFault);
  h.raw.op.reset = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kCalibrating);
}

TEST(Safety, S14_calibration_must_restart_after_reset) {
  Harness h;
  ASSERT_TRUE(h.to_standby());
  h.raw.op.emergency_stop = true;
  h.step();
  h.raw.op.emergency_stop = false;
  h.raw.op.reset = true;
  // The estimator still says "calibrated" from before; the supervisor waits for a new one.
  h.in.calibration_done = true;
  h.drive_follows = true;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kCalibrating);
  Harness& g = h;
  g.ticks_calibrating = 1000;  // estimator that never restarts its calibration
  for (int i = 0; i < 100; ++i) {
    g.in.calibration_done = true;
    g.step();
    g.ticks_calibrating = 1000;
  }
  EXPECT_EQ(g.out.mode, Mode::kCalibrating);
}

TEST(Safety, S31_every_fault_limit_and_mode_change_is_an_event_never_decimated) {
  Harness h;
  for (auto& si : h.legs) si.torque_desired_nm = 40.0;
  ASSERT_TRUE(h.to_full_assist());
  // Many things at once: all must be logged in this tick.
  h.raw.op.emergency_stop = true;
  h.raw.actuators[0].drive_fault = true;
  h.raw.actuators[1].temperature_c = 95.0;
  h.raw.bus = BusState::kBusOff;
  h.raw.previous_tick_overran = true;
  h.legs[0].torque_desired_nm = std::numeric_limits<double>::quiet_NaN();
  h.legs[1].hip_flexion_rad = deg_to_rad(120.0);
  h.in.devices[0].orientation_wxyz = {2.0, 0.0, 0.0, 0.0};
  h.in.trunk_rate_rad_s = 3.0;
  h.step();
  std::set<std::uint64_t> faults;
  for (std::size_t i = 0; i < h.out.event_count; ++i) {
    const Event& e = h.out.events[i];
    EXPECT_EQ(e.tick, h.tick - 1);
    EXPECT_EQ(e.stamp_ns, h.now_ns);
    if (e.kind == EventKind::kFault) faults.insert(e.code);
  }
  for (Fault f : {Fault::kEmergencyStop, Fault::kDriveFault, Fault::kDriveOverTemperature,
                  Fault::kCanBusOff, Fault::kTorqueNonFinite, Fault::kRangeOfMotion,
                  Fault::kOrientationInvalid, Fault::kTrunkAbnormal}) {
    EXPECT_EQ(faults.count(code(f)), 1u) << fault_name(f);
  }
  EXPECT_EQ(faults.size(), static_cast<std::size_t>(h.out.faults.count()));
  EXPECT_TRUE(h.has_event(EventKind::kModeChange, code(Mode::kAssist, Mode::kFault)));
  EXPECT_TRUE(h.has_event(EventKind::kLimit, code(Limit::kOverrunCounted)));
  // publish(): as many as fit, the rest counted, never silently lost.
  TickOutput tick_out;
  publish(h.out, tick_out);
  EXPECT_EQ(tick_out.event_count + tick_out.events_dropped, h.out.event_count);
  EXPECT_EQ(tick_out.mode, Mode::kFault);
  EXPECT_EQ(tick_out.faults, h.out.faults);
}

TEST(Supervisor, state_split_and_restore_gives_the_same_outputs) {
  Harness a;
  ASSERT_TRUE(a.to_assist());
  a.steps(123);
  Harness b = a;  // copies the supervisor and the harness; then diverge nothing
  b.sup.set_state(a.sup.state());
  for (int i = 0; i < 500; ++i) {
    a.legs[0].torque_desired_nm = 6.0 * std::sin(0.01 * i);
    b.legs[0].torque_desired_nm = a.legs[0].torque_desired_nm;
    a.step();
    b.step();
    ASSERT_EQ(a.out.torque_command_nm[0], b.out.torque_command_nm[0]);
    ASSERT_EQ(a.out.mode, b.out.mode);
  }
  // Restoring into a fresh supervisor continues identically.
  Supervisor fresh(a.cfg, a.T);
  fresh.set_state(a.sup.state());
  SupervisorOutput o1, o2;
  a.now_ns += 1'000'000;
  a.raw.stamp_ns = a.now_ns;
  a.sup.step(a.raw, a.in, a.legs, o1);
  fresh.step(a.raw, a.in, a.legs, o2);
  EXPECT_EQ(o1.torque_command_nm, o2.torque_command_nm);
  EXPECT_EQ(o1.faults, o2.faults);
}

// A disabled AK drive answers nothing: the feedback watchdog must not keep a stale condition
// alive while the drives are off, else no reset could ever leave fault; once re-enabled, the
// watchdog re-arms at the first reply and a drive that stays silent blocks assist and faults.
TEST(Safety, S14_reset_after_a_fault_while_the_disabled_drives_are_silent) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  h.raw.op.emergency_stop = true;
  h.step();
  ASSERT_EQ(h.out.mode, Mode::kFault);
  h.drive_replies = {false, false};  // disabled: silent
  h.steps(100);                      // far beyond stream_timeout_s
  h.raw.op.emergency_stop = false;
  h.raw.op.reset = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kCalibrating) << h.out.faults.bits();
  h.raw.op.reset = false;
  h.raw.op.assist = false;
  ASSERT_TRUE(h.to_standby());
  // Still silent after the enable: never seen again, so not fresh: assist is refused...
  h.raw.op.assist = true;
  h.step();
  EXPECT_EQ(h.out.mode, Mode::kStandby);
  EXPECT_TRUE(h.out.pre_assist_failures.test(PreAssistCheck::kDevicesFresh))
      << h.out.pre_assist_failures.bits();
  // ...and a drive that answers once and then falls silent latches the stale fault (S12).
  h.raw.op.assist = false;
  h.drive_replies = {true, true};
  h.steps(5);
  EXPECT_TRUE(h.out.faults.none());
  h.drive_replies = {true, false};
  h.steps(30);
  EXPECT_TRUE(h.out.faults.test(Fault::kActuatorFeedbackStale));
}

}  // namespace
}  // namespace hesa::safety::testing

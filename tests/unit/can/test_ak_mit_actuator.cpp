#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "tests/unit/can/rig.hpp"

namespace hesa::can {
namespace {

using test::Rig;

struct AkRig : Rig {
  AkModelTable table;
  AkMitDriveConfig drive;
  TransmissionConfig transmission{2.0, true, 0.1};
  ActuatorLimits limits{12.0, 0.02};
  AkMitEmulatorConfig emu_config;
  std::unique_ptr<AkMitEmulator> emu;
  std::unique_ptr<AkMitActuator> act;

  AkRig() {
    drive.motor_id = 1;
    drive.reply_can_id = 0;
    emu_config.motor_id = 1;
    emu_config.ranges = table[AkModel::kAk80_9].ranges();
    emu = std::make_unique<AkMitEmulator>(drives, emu_config);
    act = std::make_unique<AkMitActuator>(host, drive, table[AkModel::kAk80_9], transmission, limits);
    actuators.attach(Side::kRight, act.get());
    step_drives = [this](std::int64_t t) { emu->step(t); };
  }
  void start() {
    act->enable(now_ns);
    ASSERT_GT(run_until([&] { return act->status().state == ActuatorState::kEnabled; }, 10), 0)
        << act->diagnostic();
  }
  const ActuatorFeedback& fb() const { return feedback[index(Side::kRight)]; }
};

TEST(AkMitActuator, StartsWithEnterMotorModeAndAppliesTorqueThroughTheTransmission) {
  AkRig r;
  r.start();
  EXPECT_TRUE(r.emu->motor_mode());
  r.torque_nm[index(Side::kRight)] = 5.0;  // joint; motor = −5 / 2 = −2.5 N·m (inverted)
  r.emu->set_motion(1.0, 4.0);             // motor side
  r.run(3);
  EXPECT_NEAR(r.emu->last_command().torque_nm, -2.5, 36.0 / 4095.0);
  EXPECT_EQ(r.emu->last_command().kp_nm_rad, 0.0);
  EXPECT_EQ(r.emu->last_command().kd_nm_s_rad, 0.0);
  EXPECT_TRUE(r.fb().present);
  EXPECT_TRUE(r.fb().fresh);
  EXPECT_TRUE(r.fb().enabled);
  EXPECT_NEAR(r.fb().torque_nm, 5.0, 2.0 * 2 * 36.0 / 4095.0);
  EXPECT_NEAR(r.fb().position_rad, -1.0 / 2.0 - 0.1, 25.0 / 65535.0);
  EXPECT_NEAR(r.fb().velocity_rad_s, -2.0, 100.0 / 4095.0);
  EXPECT_NEAR(r.fb().temperature_c, 30.0, 0.5);
  EXPECT_EQ(r.fb().rejected_frames, 0u);
  EXPECT_GE(r.act->status().round_trip_ns, 0);
  EXPECT_FALSE(r.feedback[index(Side::kLeft)].present);
}

TEST(AkMitActuator, S1_TorqueBoundedByTheSafetyLimitBeforePacking) {
  AkRig r;
  r.start();
  r.torque_nm[index(Side::kRight)] = 100.0;
  r.run(2);
  EXPECT_NEAR(r.emu->last_command().torque_nm, -6.0, 36.0 / 4095.0);  // −12 / 2
  EXPECT_GT(r.act->status().clamped_commands, 0u);
}

TEST(AkMitActuator, S3_NonFiniteTorqueSendsZero) {
  AkRig r;
  r.start();
  r.torque_nm[index(Side::kRight)] = std::numeric_limits<double>::quiet_NaN();
  r.run(2);
  EXPECT_NEAR(r.emu->last_command().torque_nm, 0.0, 36.0 / 4095.0);
  EXPECT_EQ(r.emu->applied_torque_nm(), r.emu->last_command().torque_nm);
  EXPECT_EQ(r.act->status().non_finite_commands, 2u);
}

TEST(AkMitActuator, S15_CommandEveryTick) {
  AkRig r;
  r.start();
  const auto before = r.emu->commands_received();
  r.run(100);
  EXPECT_EQ(r.emu->commands_received() - before, 100u);
}

TEST(AkMitActuator, S12_SilentDriveGoesStaleAndSaysWhatItSentAndGot) {
  AkRig r;
  r.start();
  r.run(5);
  r.emu->set_silent(true);
  r.run(1);
  r.run(1);
  EXPECT_FALSE(r.fb().fresh);
  r.run(25);
  EXPECT_EQ(r.act->status().state, ActuatorState::kNoResponse);
  EXPECT_FALSE(r.fb().enabled);
  const std::string d = r.act->diagnostic();
  EXPECT_NE(d.find("AK80-9 motor 1"), std::string::npos) << d;
  EXPECT_NE(d.find("replies stopped"), std::string::npos) << d;
  EXPECT_NE(d.find("last sent: 0x001 [8] 7F FF 7F F0 00 00 07 FF"), std::string::npos) << d;
  EXPECT_NE(d.find("last received from it: 0x000 [8] 01"), std::string::npos) << d;
  // No automatic recovery (S14) when replies come back.
  r.emu->set_silent(false);
  r.run(5);
  EXPECT_EQ(r.act->status().state, ActuatorState::kNoResponse);
}

TEST(AkMitActuator, MissingDriveFailsStartUpWithADiagnostic) {
  AkRig r;
  r.step_drives = nullptr;  // nobody on the bus
  r.act->enable(r.now_ns);
  r.run(600);
  EXPECT_EQ(r.act->status().state, ActuatorState::kNoResponse);
  const std::string d = r.act->diagnostic();
  EXPECT_NE(d.find("no valid reply to enter-motor-mode"), std::string::npos) << d;
  EXPECT_NE(d.find("last received from it: nothing"), std::string::npos) << d;
}

TEST(AkMitActuator, S29_AnswerForAnotherIdIsRejectedAndCounted) {
  AkRig r;
  r.start();
  r.run(2);
  r.emu->set_answer_as(2);
  r.run(2);  // a reply arrives in the tick after its command
  r.run(1);
  EXPECT_FALSE(r.fb().fresh);
  EXPECT_EQ(r.fb().rejected_frames, 1u) << "one reply per tick, nobody claims it";
  EXPECT_GE(r.actuators.unclaimed_frames(), 2u);
  EXPECT_EQ(r.actuators.last_unclaimed().data[0], 2);
}

TEST(AkMitActuator, S29_WrongLengthAndBadErrorCodeAreRejected) {
  AkRig r;
  r.start();
  r.emu->set_reply_length(6);
  r.run(3);
  EXPECT_FALSE(r.fb().fresh);
  EXPECT_EQ(r.fb().rejected_frames, 1u);
  EXPECT_EQ(r.act->status().frames.count[static_cast<std::size_t>(Reject::kWrongLength)], 2u);
  r.emu->set_reply_length(8);
  r.emu->set_error_code(9);  // no such code
  r.run(3);
  EXPECT_FALSE(r.fb().fresh);
  EXPECT_FALSE(r.fb().drive_fault);
  EXPECT_EQ(r.act->status().frames.count[static_cast<std::size_t>(Reject::kOutOfRange)], 2u);  // the first poll still saw a short one
}

TEST(AkMitActuator, S30_DriveErrorCodeBecomesAFaultAndZeroTorque) {
  AkRig r;
  r.start();
  r.torque_nm[index(Side::kRight)] = 4.0;
  r.run(3);
  r.emu->set_error_code(1);  // over-temperature
  r.run(3);
  EXPECT_TRUE(r.fb().drive_fault);
  EXPECT_EQ(r.fb().error_code, 1u);
  EXPECT_EQ(r.act->status().state, ActuatorState::kFault);
  EXPECT_NEAR(r.emu->last_command().torque_nm, 0.0, 36.0 / 4095.0);
  EXPECT_NE(r.act->diagnostic().find("over-temperature"), std::string::npos);
}

TEST(AkMitActuator, DisableSendsZeroThenExitMotorMode) {
  AkRig r;
  r.start();
  r.torque_nm[index(Side::kRight)] = 4.0;
  r.run(2);
  r.act->disable(r.now_ns);
  r.emu->step(r.now_ns);
  EXPECT_FALSE(r.emu->motor_mode());
  EXPECT_EQ(r.emu->applied_torque_nm(), 0.0);
  const auto before = r.emu->commands_received();
  r.run(5);
  EXPECT_EQ(r.emu->commands_received(), before) << "disabled: nothing is sent";
}

TEST(AkMitActuator, TwoDrivesShareTheReplyId) {
  AkRig r;
  AkMitEmulatorConfig c2 = r.emu_config;
  c2.motor_id = 2;
  c2.temperature_c = 50.0;
  AkMitEmulator emu2(r.drives, c2);
  AkMitDriveConfig d2 = r.drive;
  d2.motor_id = 2;
  AkMitActuator left(r.host, d2, r.table[AkModel::kAk80_9], TransmissionConfig{}, r.limits);
  r.actuators.attach(Side::kLeft, &left);
  r.step_drives = [&](std::int64_t t) {
    CanFrame f;
    while (r.drives.receive(f, 0)) {
      r.emu->handle(f, t);
      emu2.handle(f, t);
    }
  };
  r.actuators.enable_all(r.now_ns);
  r.run(3);
  EXPECT_EQ(left.status().state, ActuatorState::kEnabled);
  EXPECT_EQ(r.act->status().state, ActuatorState::kEnabled);
  EXPECT_NEAR(r.feedback[index(Side::kLeft)].temperature_c, 50.0, 0.5);
  EXPECT_NEAR(r.fb().temperature_c, 30.0, 0.5);
  EXPECT_EQ(r.fb().rejected_frames, 0u);
  EXPECT_EQ(r.feedback[index(Side::kLeft)].rejected_frames, 0u);
}

TEST(AkMitActuator, ConfigErrorsAreRefusedAtConstruction) {
  InProcessBus wire;
  auto& e = wire.add_endpoint();
  AkModelTable t;
  AkMitDriveConfig d;
  d.reply_can_id = 1;
  d.motor_id = 1;
  EXPECT_THROW(AkMitActuator(e, d, t[AkModel::kAk80_9], {}, {12.0, 0.02}), std::invalid_argument);
  d.reply_can_id = 0;
  EXPECT_THROW(AkMitActuator(e, d, t[AkModel::kAk80_9], {}, {0.0, 0.02}), std::invalid_argument);
}

}  // namespace
}  // namespace hesa::can

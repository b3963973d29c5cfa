#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/units.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/cia402_emulator.hpp"
#include "tests/unit/can/rig.hpp"

namespace hesa::can {
namespace {

using test::Rig;
using cia402::DriveState;

struct CoRig : Rig {
  Cia402DriveConfig drive;
  TransmissionConfig transmission{2.0, false, 0.0};
  ActuatorLimits limits{12.0, 0.02};
  Cia402EmulatorConfig emu_config;
  std::unique_ptr<Cia402Emulator> emu;
  std::unique_ptr<Cia402Actuator> act;
  std::unique_ptr<CanopenMaster> master;
  bool host_alive = true;

  CoRig() {
    drive.node_id = 3;
    emu_config.node_id = 3;
    emu_config.rated_torque_nm = 2.5;
    emu = std::make_unique<Cia402Emulator>(drives, emu_config);
    act = std::make_unique<Cia402Actuator>(host, drive, transmission, limits);
    master = std::make_unique<CanopenMaster>(host, 127, 10);
    actuators.attach(Side::kLeft, act.get());
    actuators.set_canopen_master(master.get());
    step_drives = [this](std::int64_t t) { emu->step(t); };
  }
  void start() {
    act->enable(now_ns);
    ASSERT_GT(run_until([&] { return act->status().state == ActuatorState::kEnabled; }, 200), 0)
        << act->diagnostic();
  }
  const ActuatorFeedback& fb() const { return feedback[index(Side::kLeft)]; }
};

TEST(Cia402Actuator, StartUpConfiguresTheDriveAndReachesOperationEnabled) {
  CoRig r;
  r.start();
  EXPECT_EQ(r.emu->state(), DriveState::kOperationEnabled);
  EXPECT_EQ(r.emu->nmt_state(), canopen::NmtState::kOperational);
  EXPECT_DOUBLE_EQ(r.act->rated_torque_nm(), 2.5);
  // 0x6072 from the safety limit: 12 N·m at the joint / ratio 2 = 6 N·m motor = 2400 ‰ of 2.5.
  EXPECT_EQ(r.emu->max_torque_permille(), 2400);
  EXPECT_EQ(r.emu->heartbeat_period_ms(), 10);                 // S15 producer
  EXPECT_EQ(r.emu->consumer_heartbeat(), (127u << 16) | 30u);  // S15 consumer, 3 × 10 ms
  EXPECT_EQ(r.emu->target_torque_permille(), 0) << "enable sequence with target torque 0";
}

TEST(Cia402Actuator, CstTorqueAndFeedbackThroughThePdos) {
  CoRig r;
  r.start();
  r.torque_nm[index(Side::kLeft)] = 2.0;  // joint → 1 N·m motor → 400 ‰
  r.emu->set_motion(2.0 * hesa::kPi, -hesa::kPi);     // one motor revolution, −½ rev/s
  r.run(3);
  EXPECT_EQ(r.emu->target_torque_permille(), 400);
  EXPECT_DOUBLE_EQ(r.emu->applied_torque_nm(), 1.0);
  EXPECT_TRUE(r.fb().fresh);
  EXPECT_TRUE(r.fb().enabled);
  EXPECT_NEAR(r.fb().torque_nm, 2.0, 1e-9);
  EXPECT_NEAR(r.fb().position_rad, hesa::kPi, 1e-9);
  EXPECT_NEAR(r.fb().velocity_rad_s, -hesa::kPi / 2.0, 1e-9);
  EXPECT_GE(r.act->status().round_trip_ns, 0);
  EXPECT_EQ(r.emu->syncs_received(), static_cast<std::uint64_t>(r.now_ns / test::kTickNs));
}

TEST(Cia402Actuator, S1_TorqueBoundedByLimitAndByTheDriveMaxTorque) {
  CoRig r;
  r.start();
  r.torque_nm[index(Side::kLeft)] = 50.0;
  r.run(2);
  EXPECT_EQ(r.emu->target_torque_permille(), 2400);
  r.torque_nm[index(Side::kLeft)] = std::numeric_limits<double>::infinity();
  r.run(2);
  EXPECT_EQ(r.emu->target_torque_permille(), 0);
  EXPECT_EQ(r.act->status().non_finite_commands, 2u);
}

TEST(Cia402Actuator, FaultResetOnEnable) {
  CoRig r;
  r.emu->inject_fault(0x2310);
  r.emu->clear_fault();  // cause gone, the drive still sits in fault
  r.run(2);
  EXPECT_EQ(r.emu->state(), DriveState::kFault);
  r.start();
  EXPECT_EQ(r.emu->state(), DriveState::kOperationEnabled);
}

TEST(Cia402Actuator, S30_EmcyLatchesAFaultWithTheDriveCode) {
  CoRig r;
  r.start();
  r.torque_nm[index(Side::kLeft)] = 2.0;
  r.run(3);
  r.emu->inject_fault(0x4310);  // drive temperature
  r.run(3);
  EXPECT_TRUE(r.fb().drive_fault);
  EXPECT_EQ(r.fb().error_code, 0x4310u);
  EXPECT_FALSE(r.fb().enabled);
  EXPECT_EQ(r.act->status().state, ActuatorState::kFault);
  EXPECT_EQ(r.emu->applied_torque_nm(), 0.0);
  EXPECT_EQ(r.emu->target_torque_permille(), 0);
  const std::string d = r.act->diagnostic();
  EXPECT_NE(d.find("EMCY 0x4310 (temperature)"), std::string::npos) << d;
  r.emu->clear_fault();
  r.run(5);
  EXPECT_EQ(r.act->status().state, ActuatorState::kFault) << "no automatic restart (S14)";
  r.start();  // explicit re-enable resets it
  EXPECT_FALSE(r.act->status().drive_fault);
}

TEST(Cia402Actuator, SdoAbortFailsStartUpAndNamesTheObjectAndCode) {
  CoRig r;
  r.emu_config.accept_cst = false;
  r.emu = std::make_unique<Cia402Emulator>(r.drives, r.emu_config);
  r.act->enable(r.now_ns);
  r.run(50);
  EXPECT_EQ(r.act->status().state, ActuatorState::kStartFailed);
  const std::string d = r.act->diagnostic();
  EXPECT_NE(d.find("SDO download 0x6060:00"), std::string::npos) << d;
  EXPECT_NE(d.find("abort code 0x06090030 (invalid value for parameter)"), std::string::npos) << d;
  EXPECT_NE(d.find("last sent: 0x603 [8] 2F 60 60 00 0A 00 00 00"), std::string::npos) << d;
  EXPECT_NE(d.find("0x583 [8] 80 60 60 00 30 00 09 06"), std::string::npos) << d;
}

TEST(Cia402Actuator, MissingDriveSaysWhatWasSentAndThatNothingCameBack) {
  CoRig r;
  r.step_drives = nullptr;
  r.act->enable(r.now_ns);
  r.run(100);
  EXPECT_EQ(r.act->status().state, ActuatorState::kNoResponse);
  const std::string d = r.act->diagnostic();
  EXPECT_NE(d.find("CiA 402 node 3"), std::string::npos) << d;
  EXPECT_NE(d.find("no answer to the SDO request"), std::string::npos) << d;
  EXPECT_NE(d.find("SDO upload 0x6076:00"), std::string::npos) << d;
  EXPECT_NE(d.find("last sent: 0x603 [8] 40 76 60 00"), std::string::npos) << d;
  EXPECT_NE(d.find("last received from it: nothing"), std::string::npos) << d;
}

TEST(Cia402Actuator, S15_DriveHeartbeatLostIsNoResponse) {
  CoRig r;
  r.start();
  r.run(10);
  r.emu->set_heartbeat_enabled(false);
  r.run(40);
  EXPECT_EQ(r.act->status().state, ActuatorState::kNoResponse);
  EXPECT_NE(r.act->diagnostic().find("heartbeat lost"), std::string::npos);
}

TEST(Cia402Actuator, S15_DeadHostStopsTheDriveThroughItsHeartbeatConsumer) {
  CoRig r;
  r.start();
  r.torque_nm[index(Side::kLeft)] = 2.0;
  r.run(5);
  ASSERT_GT(r.emu->applied_torque_nm(), 0.5);
  // The host dies: nothing more is sent; only the drive keeps running.
  std::int64_t t = r.now_ns;
  for (int i = 0; i < 40; ++i) {
    t += test::kTickNs;
    r.wire.set_time_ns(t);
    r.emu->step(t);
  }
  EXPECT_EQ(r.emu->state(), DriveState::kFault);
  EXPECT_EQ(r.emu->applied_torque_nm(), 0.0);
}

TEST(Cia402Actuator, S29_BadPdosAreRejectedAndNeverDecoded) {
  CoRig r;
  r.start();
  r.run(2);
  r.drives.send(CanFrame::make(0x183, {0x37, 0x02, 0x00}));        // TPDO1, wrong length
  r.drives.send(CanFrame::make(0x183, {0x03, 0x00, 0x00, 0x10}));  // undefined statusword
  r.drives.send(CanFrame::make(0x383, {1, 2, 3, 4}));              // TPDO3 was never mapped
  r.drives.send(CanFrame::make(0x185, {0x37, 0x02, 0x00, 0x10}));  // node 5: not configured
  r.tick();
  EXPECT_EQ(r.fb().rejected_frames, 4u);
  EXPECT_EQ(r.act->status().frames.count[static_cast<std::size_t>(Reject::kWrongLength)], 1u);
  EXPECT_EQ(r.act->status().frames.count[static_cast<std::size_t>(Reject::kOutOfRange)], 1u);
  EXPECT_EQ(r.act->status().frames.count[static_cast<std::size_t>(Reject::kUnexpected)], 1u);
  EXPECT_EQ(r.actuators.unclaimed_frames(), 1u);
  EXPECT_EQ(r.act->status().state, ActuatorState::kEnabled);
}

TEST(Cia402Actuator, S28_BusOffIsVisibleToTheCommandStage) {
  CoRig r;
  r.start();
  r.wire.inject_error(make_error_frame(kErrController, kErrCtrlTxPassive));
  r.tick();
  EXPECT_EQ(r.actuators.state(), BusState::kPassive);
  r.wire.inject_error(make_error_frame(kErrBusOff));
  r.tick();
  EXPECT_EQ(r.actuators.state(), BusState::kBusOff);
}

TEST(Cia402Actuator, DisableSendsDisableVoltage) {
  CoRig r;
  r.start();
  r.torque_nm[index(Side::kLeft)] = 2.0;
  r.run(2);
  r.act->disable(r.now_ns);
  r.run(2);
  EXPECT_EQ(r.emu->state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(r.emu->applied_torque_nm(), 0.0);
}

}  // namespace
}  // namespace hesa::can

// CiA 402 state machine and CST process data, golden values from REFERENCE.md §6.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "drivers/can/cia402.hpp"
#include "tests/unit/can/golden.hpp"

namespace hesa::can::cia402 {
namespace {

using test::frame_is;

TEST(Cia402Codec, StatuswordMasksIgnoreOtherBits) {
  EXPECT_EQ(decode_statusword(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250), DriveState::kSwitchOnDisabled);  // + voltage, remote
  EXPECT_EQ(decode_statusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), DriveState::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x021F), DriveState::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0218), DriveState::kFault);
  EXPECT_EQ(decode_statusword(0x0008), DriveState::kFault);
  EXPECT_EQ(decode_statusword(0x0003), DriveState::kUnknown);
  for (auto s : {DriveState::kNotReadyToSwitchOn, DriveState::kSwitchOnDisabled,
                 DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn,
                 DriveState::kOperationEnabled, DriveState::kQuickStopActive,
                 DriveState::kFaultReactionActive, DriveState::kFault}) {
    EXPECT_EQ(decode_statusword(encode_statusword(s)), s) << drive_state_name(s);
  }
}

TEST(Cia402Codec, EnableSequenceFromFault) {
  // [fault → 0x80] → 0x06 → 0x07 → 0x0F, with a falling edge if the reset needs repeating.
  EXPECT_EQ(enable_step(DriveState::kFault, 0x0000), 0x0080);
  EXPECT_EQ(enable_step(DriveState::kFault, 0x0080), 0x0000);
  EXPECT_EQ(enable_step(DriveState::kSwitchOnDisabled, 0x0080), 0x0006);
  EXPECT_EQ(enable_step(DriveState::kReadyToSwitchOn, 0x0006), 0x0007);
  EXPECT_EQ(enable_step(DriveState::kSwitchedOn, 0x0007), 0x000F);
  EXPECT_EQ(enable_step(DriveState::kOperationEnabled, 0x000F), 0x000F);
  EXPECT_EQ(enable_step(DriveState::kQuickStopActive, 0x000F), 0x0000);
}

TEST(Cia402Codec, DriveSideTransitionsFollowTheProfile) {
  using S = DriveState;
  // Walk the enable sequence through the drive side.
  S s = S::kFault;
  std::uint16_t prev = 0;
  for (int i = 0; i < 8 && s != S::kOperationEnabled; ++i) {
    const std::uint16_t cw = enable_step(s, prev);
    s = apply_controlword(s, cw, prev, false);
    prev = cw;
  }
  EXPECT_EQ(s, S::kOperationEnabled);
  EXPECT_EQ(apply_controlword(S::kFault, 0x80, 0x00, true), S::kFault) << "fault still present";
  EXPECT_EQ(apply_controlword(S::kFault, 0x80, 0x80, false), S::kFault) << "no rising edge";
  EXPECT_EQ(apply_controlword(S::kOperationEnabled, kCwQuickStop, 0x0F, false), S::kQuickStopActive);
  EXPECT_EQ(apply_controlword(S::kOperationEnabled, kCwSwitchOn, 0x0F, false), S::kSwitchedOn);
  EXPECT_EQ(apply_controlword(S::kOperationEnabled, kCwShutdown, 0x0F, false), S::kReadyToSwitchOn);
  EXPECT_EQ(apply_controlword(S::kOperationEnabled, kCwDisableVoltage, 0x0F, false),
            S::kSwitchOnDisabled);
  EXPECT_EQ(apply_controlword(S::kSwitchOnDisabled, kCwEnableOperation, 0, false),
            S::kSwitchOnDisabled)
      << "cannot skip the shutdown step";
}

TEST(Cia402Codec, CommandPdoBothDirections) {
  EXPECT_TRUE(frame_is(encode_command_pdo(1, {0x000F, 250}),
                       CanFrame::make(0x201, {0x0F, 0x00, 0xFA, 0x00})));
  EXPECT_TRUE(frame_is(encode_command_pdo(1, {0x000F, -250}),
                       CanFrame::make(0x201, {0x0F, 0x00, 0x06, 0xFF})));
  CommandPdo c;
  ASSERT_EQ(decode_command_pdo(CanFrame::make(0x201, {0x06, 0x00, 0x00, 0x80}), 1, c), Reject::kNone);
  EXPECT_EQ(c.controlword, 0x0006);
  EXPECT_EQ(c.target_torque_permille, -32768);
}

TEST(Cia402Codec, StatusAndMotionPdoBothDirections) {
  EXPECT_TRUE(frame_is(encode_status_pdo(1, {0x0237, -1000}),
                       CanFrame::make(0x181, {0x37, 0x02, 0x18, 0xFC})));
  EXPECT_TRUE(frame_is(encode_motion_pdo(1, {100000, -2000}),
                       CanFrame::make(0x281, {0xA0, 0x86, 0x01, 0x00, 0x30, 0xF8, 0xFF, 0xFF})));
  StatusPdo s;
  ASSERT_EQ(decode_status_pdo(CanFrame::make(0x181, {0x37, 0x02, 0x18, 0xFC}), 1, s), Reject::kNone);
  EXPECT_EQ(s.statusword, 0x0237);
  EXPECT_EQ(s.torque_actual_permille, -1000);
  MotionPdo m;
  ASSERT_EQ(decode_motion_pdo(CanFrame::make(0x281, {0xFF, 0xFF, 0xFF, 0x7F, 0x00, 0x00, 0x00, 0x80}),
                              1, m),
            Reject::kNone);
  EXPECT_EQ(m.position_counts, 2147483647);
  EXPECT_EQ(m.velocity_counts_s, -2147483647 - 1);
}

TEST(Cia402Codec, S29_PdoRejects) {
  StatusPdo s;
  s.statusword = 0xBEEF;
  EXPECT_EQ(decode_status_pdo(CanFrame::make(0x181, {0x37, 0x02, 0x18}), 1, s), Reject::kWrongLength);
  EXPECT_EQ(decode_status_pdo(CanFrame::make(0x182, {0x37, 0x02, 0x18, 0xFC}), 1, s),
            Reject::kUnknownId);
  MotionPdo m;
  EXPECT_EQ(decode_motion_pdo(CanFrame::make(0x281, {0, 0, 0, 0}), 1, m), Reject::kWrongLength);
  EXPECT_EQ(s.statusword, 0xBEEF);
}

TEST(Cia402Codec, TorquePerMilleOfRatedWithClamp) {
  bool clamped = true;
  EXPECT_EQ(torque_to_permille(1.0, 2.5, 2000, &clamped), 400);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(torque_to_permille(-1.0, 2.5, 2000, &clamped), -400);
  EXPECT_EQ(torque_to_permille(6.0, 2.5, 2000, &clamped), 2000);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(torque_to_permille(-6.0, 2.5, 2000, &clamped), -2000);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(torque_to_permille(std::numeric_limits<double>::quiet_NaN(), 2.5, 2000, &clamped), 0);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(torque_to_permille(1e9, 2.5, 0xFFFF, &clamped), 32767);
  EXPECT_DOUBLE_EQ(permille_to_torque(-400, 2.5), -1.0);
  EXPECT_EQ(max_torque_permille(12.0, 2.5), 4800);
  EXPECT_EQ(max_torque_permille(12.0, 0.0), 0);
  EXPECT_EQ(max_torque_permille(1e6, 1.0), 0x7FFF);
}

TEST(Cia402Codec, CstMappingsAreTheConfiguredLayout) {
  EXPECT_EQ(canopen::pdo_length(rpdo1_mapping()), 4u);
  EXPECT_EQ(canopen::pdo_length(tpdo1_mapping()), 4u);
  EXPECT_EQ(canopen::pdo_length(tpdo2_mapping()), 8u);
  EXPECT_EQ(tpdo2_mapping().entries[0].index, kPositionActual);
  EXPECT_EQ(tpdo2_mapping().entries[1].index, kVelocityActual);
}

}  // namespace
}  // namespace hesa::can::cia402

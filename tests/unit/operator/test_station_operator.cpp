// The operator station's commands on the control thread (apps/support/station_operator.hpp),
// in simulated time: each decision and its acknowledgement from the mode it met (S14, S16,
// S18, S25, S35), no DDS.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "apps/support/setup.hpp"
#include "apps/support/station_operator.hpp"

namespace hesa {
namespace {

const std::string kDefaultFile = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";
constexpr std::int64_t kT = 2'000'000;  // 500 Hz

struct Fixture {
  HesaConfig file = load_hesa_config(kDefaultFile);
  controller::Cycle cycle{make_cycle_config(file, SampleUnits::kRaw, std::nullopt, nullptr)};
  std::unique_ptr<CommandQueue> commands = std::make_unique<CommandQueue>();
  std::unique_ptr<AckQueue> acks = std::make_unique<AckQueue>();
  StationOperator op{cycle, *commands, *acks, {}};
  TickOutput last;
  OperatorCommand cmd;
  std::int64_t now_ns = 1'000'000'000;
  std::uint64_t sequence = 1;

  void send(StationCommand c, const char* id = "clinician") {
    StationMessage m;
    m.command = c;
    m.sequence = sequence++;
    std::strncpy(m.operator_id.data(), id, m.operator_id.size() - 1);
    m.received_ns = now_ns;
    ASSERT_TRUE(commands->try_push(m));
  }
  /// One tick: the previous tick ended in `mode`.
  void tick(Mode mode) {
    last.mode = mode;
    cmd = OperatorCommand{};
    op.command(now_ns, last, cmd);
    now_ns += kT;
  }
  bool ack(StationAck& a) { return acks->try_pop(a); }
};

TEST(StationOperator, S35_start_refused_outside_standby_with_the_mode_named) {
  Fixture f;
  f.send(StationCommand::kStart);
  f.tick(Mode::kCalibrating);
  EXPECT_FALSE(f.cmd.assist);
  StationAck a;
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kNotInStandby);
  const auto text = describe(a, f.file.cycle.assist);
  EXPECT_FALSE(text.accepted);
  EXPECT_EQ(text.reason, "mode calibrating: start is accepted in standby only");
  EXPECT_EQ(text.operator_id, "clinician");
  EXPECT_EQ(text.sequence, 1u);
}

TEST(StationOperator, S35_start_is_acknowledged_by_its_outcome) {
  Fixture f;
  f.send(StationCommand::kStart);
  f.tick(Mode::kStandby);
  EXPECT_TRUE(f.cmd.assist);
  EXPECT_TRUE(f.cmd.link_alive);  // the command itself shows the station alive
  StationAck a;
  EXPECT_FALSE(f.ack(a));  // decided one tick later
  f.tick(Mode::kAssist);
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kApplied);
  EXPECT_TRUE(f.cmd.assist);
  // A second start while assisting is refused; the first keeps running.
  f.send(StationCommand::kStart);
  f.tick(Mode::kAssist);
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kAlreadyAssisting);
  EXPECT_TRUE(f.cmd.assist);
  // The mode left assist (a stop, a fault, the link-loss ramp): the request is withdrawn and
  // stays withdrawn without a new start.
  f.tick(Mode::kStandby);
  EXPECT_FALSE(f.cmd.assist);
  for (int i = 0; i < 100; ++i) f.tick(Mode::kStandby);
  EXPECT_FALSE(f.cmd.assist);
}

TEST(StationOperator, S25_start_the_supervisor_refused_names_the_failed_checks) {
  Fixture f;
  f.send(StationCommand::kStart);
  f.tick(Mode::kStandby);
  f.tick(Mode::kStandby);  // the supervisor did not enter assist
  StationAck a;
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kPreAssist);
  EXPECT_FALSE(f.cmd.assist);  // withdrawn: no assistance starting later by itself
  // The Cycle never ran: its checks are the defaults (nothing failed yet) -- the text says so.
  const auto text = describe(a, f.file.cycle.assist);
  EXPECT_EQ(text.reason.rfind("pre-assist checks failed (S25): ", 0), 0u) << text.reason;
}

TEST(StationOperator, S16_estop_zero_this_tick_held_until_reset_then_one_reset_edge) {
  Fixture f;
  f.send(StationCommand::kStart);
  f.tick(Mode::kStandby);
  f.tick(Mode::kAssist);
  f.send(StationCommand::kEmergencyStop);
  f.tick(Mode::kAssist);
  EXPECT_TRUE(f.cmd.emergency_stop);  // the tick that takes it
  EXPECT_FALSE(f.cmd.assist);
  StationAck a;
  ASSERT_TRUE(f.ack(a));  // the start
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.command, StationCommand::kEmergencyStop);
  EXPECT_EQ(a.code, AckCode::kApplied);
  for (int i = 0; i < 50; ++i) {
    f.tick(Mode::kFault);
    EXPECT_TRUE(f.cmd.emergency_stop);
  }
  f.send(StationCommand::kStart);  // refused while the e-stop is held
  f.tick(Mode::kFault);
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kEmergencyStopHeld);
  f.send(StationCommand::kReset);
  f.tick(Mode::kFault);
  EXPECT_FALSE(f.cmd.emergency_stop);
  EXPECT_TRUE(f.cmd.reset);
  f.tick(Mode::kCalibrating);  // the supervisor cleared the fault
  EXPECT_FALSE(f.cmd.reset);   // one tick long
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.command, StationCommand::kReset);
  EXPECT_EQ(a.code, AckCode::kApplied);
  EXPECT_FALSE(f.cmd.assist);  // S14: a new start is needed
}

TEST(StationOperator, S14_reset_refused_by_the_supervisor_and_with_nothing_to_reset) {
  Fixture f;
  f.send(StationCommand::kReset);
  f.tick(Mode::kStandby);
  StationAck a;
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kNothingToReset);
  f.send(StationCommand::kReset);
  f.tick(Mode::kFault);
  f.tick(Mode::kFault);  // a condition is still present
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kResetRefused);
}

TEST(StationOperator, S18_link_alive_only_while_the_commanding_station_is_heard) {
  Fixture f;
  f.tick(Mode::kStandby);
  EXPECT_FALSE(f.cmd.link_alive);  // nobody heard yet
  f.send(StationCommand::kHeartbeat);
  f.tick(Mode::kStandby);
  EXPECT_TRUE(f.cmd.link_alive);
  StationAck a;
  EXPECT_FALSE(f.ack(a));  // heartbeats are not acknowledged
  f.send(StationCommand::kStart);
  f.tick(Mode::kStandby);
  f.tick(Mode::kAssist);
  // Another station's heartbeats do not keep the commanding station's link.
  const auto ticks = static_cast<int>(kLinkAliveS * 1e9 / kT);
  for (int i = 0; i < ticks + 5; ++i) {
    if (i % 10 == 0) f.send(StationCommand::kHeartbeat, "visitor");
    f.tick(Mode::kAssist);
    if (i < ticks - 2) {
      EXPECT_TRUE(f.cmd.link_alive) << i;
    }
  }
  EXPECT_FALSE(f.cmd.link_alive);
  f.send(StationCommand::kHeartbeat);
  f.tick(Mode::kAssist);
  EXPECT_TRUE(f.cmd.link_alive);
}

TEST(StationOperator, S5_parameter_set_goes_to_the_cycle_for_the_stride_boundary) {
  Fixture f;
  StationMessage m;
  m.command = StationCommand::kSet;
  m.sequence = 77;
  std::strncpy(m.operator_id.data(), "clinician", 31);
  m.assist = f.file.cycle.assist;
  m.assist.hesa_phase.peak_torque.in_unit = 0.06;
  m.assist.revision = 77;
  ASSERT_TRUE(f.commands->try_push(m));
  EXPECT_FALSE(f.cycle.assist().state().pending[0]);
  f.tick(Mode::kAssist);
  EXPECT_TRUE(f.cycle.assist().state().pending[0]);
  EXPECT_TRUE(f.cycle.assist().state().pending[1]);
  StationAck a;
  ASSERT_TRUE(f.ack(a));
  EXPECT_EQ(a.code, AckCode::kApplied);
  EXPECT_EQ(a.revision, 77u);
}

}  // namespace
}  // namespace hesa

// The command thread's half of the operator station (apps/support/operator_link.hpp): parsing,
// sequence numbers, and parameter changes checked like the device file (S37), refused with the
// reason text the acknowledgement carries.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "apps/support/operator_link.hpp"

namespace hesa {
namespace {

const std::string kDefaultFile = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";

struct Intake {
  HesaConfig file = load_hesa_config(kDefaultFile);
  std::unique_ptr<CommandQueue> queue = std::make_unique<CommandQueue>();
  CommandIntake intake{file, *queue};
  std::uint64_t sequence = 10;

  StationMessage take(const std::string& command, const std::string& parameters = "",
                      const std::string& id = "clinician") {
    dds::CommandValues c;
    c.sequence = sequence++;
    c.operator_id = id;
    c.command = command;
    c.parameters = parameters;
    intake.take(c, 123);
    StationMessage m;
    EXPECT_TRUE(queue->try_pop(m)) << command;
    return m;
  }
  static std::string reason(const StationMessage& m) { return std::string(m.reason.data()); }
};

TEST(CommandIntake, commands_parsed_and_unknown_ones_refused) {
  Intake t;
  StationMessage m = t.take("estop");
  EXPECT_EQ(m.command, StationCommand::kEmergencyStop);
  EXPECT_FALSE(m.refused);
  EXPECT_EQ(m.received_ns, 123);
  EXPECT_STREQ(m.operator_id.data(), "clinician");
  m = t.take("launch");
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m),
            "unknown command 'launch' (start, stop, estop, reset, set, heartbeat)");
  m = t.take("start", "", "");
  EXPECT_TRUE(m.refused);
  m = t.take("start", "", std::string(32, 'x'));
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m), "operator_id must have 1 to 31 characters");
}

TEST(CommandIntake, a_repeated_or_stale_sequence_is_refused_per_operator) {
  Intake t;
  t.sequence = 100;
  EXPECT_FALSE(t.take("stop").refused);
  t.sequence = 100;
  StationMessage m = t.take("stop");
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m),
            "sequence 100 is not after 100, the last one from clinician (a repeated or stale "
            "command)");
  t.sequence = 50;
  EXPECT_FALSE(t.take("stop", "", "other").refused);  // another station has its own numbers
  t.sequence = 101;
  EXPECT_FALSE(t.take("stop").refused);
}

TEST(CommandIntake, S37_parameter_changes_checked_like_the_device_file) {
  Intake t;
  StationMessage m = t.take("set", "assist.hesa_phase.peak_torque=0.06");
  ASSERT_FALSE(m.refused) << Intake::reason(m);
  EXPECT_EQ(m.command, StationCommand::kSet);
  EXPECT_DOUBLE_EQ(m.assist.hesa_phase.peak_torque.in_unit, 0.06);
  EXPECT_EQ(m.assist.revision, m.sequence);
  // Everything else is the running set.
  EXPECT_DOUBLE_EQ(m.assist.hesa_phase.phase_shift, t.file.cycle.assist.hesa_phase.phase_shift);
  EXPECT_EQ(m.assist.strategy, t.file.cycle.assist.strategy);

  m = t.take("set", "assist.hesa_phase.peak_torque=40");
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m),
            "assist.hesa_phase.peak_torque = 40 is outside its allowed range [0, 30]");
  EXPECT_DOUBLE_EQ(m.value, 40.0);
  EXPECT_DOUBLE_EQ(m.threshold, 30.0);
  // Within the key's range, but 0.2 Nm/kg x 75 kg = 15 Nm > torque_max_nm (S37).
  m = t.take("set", "assist.hesa_phase.peak_torque=0.2");
  EXPECT_TRUE(m.refused);
  EXPECT_NE(Intake::reason(m).find("above safety.torque_max_nm = 12 Nm"), std::string::npos)
      << Intake::reason(m);
  m = t.take("set", "assist.ramp_in_s=0.1");  // S5: shorter than safety.ramp_time_s
  EXPECT_TRUE(m.refused);
  m = t.take("set", "assist.hesa_phase.peak_torque=nan");
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m), "assist.hesa_phase.peak_torque = 'nan' is not a finite number");
  m = t.take("set", "safety.torque_max_nm=20");
  EXPECT_TRUE(m.refused);
  m = t.take("set", "assist.bench_mode=true");
  EXPECT_TRUE(m.refused);
  m = t.take("set", "assist.no_such_key=1");
  EXPECT_TRUE(m.refused);
  EXPECT_EQ(Intake::reason(m), "assist.no_such_key: no such key (see `hesa config schema`)");
  m = t.take("set", "assist.strategy=spline_profile;assist.spline_profile.flexion_peak_torque=0.1");
  EXPECT_FALSE(m.refused) << Intake::reason(m);
  EXPECT_EQ(m.assist.strategy, controller::StrategyKind::kSplineProfile);
  // A refused change leaves the running set; the next change builds on the last accepted one.
  m = t.take("set", "assist.spline_profile.flexion_peak=0.65");
  ASSERT_FALSE(m.refused) << Intake::reason(m);
  EXPECT_EQ(m.assist.strategy, controller::StrategyKind::kSplineProfile);
  EXPECT_DOUBLE_EQ(m.assist.hesa_phase.peak_torque.in_unit, 0.06);
  EXPECT_TRUE(t.take("set", "").refused);
  EXPECT_TRUE(t.take("set", "assist.ramp_in_s").refused);
}

TEST(CommandIntake, heartbeats_are_never_refused_or_sequenced) {
  Intake t;
  t.sequence = 5;
  EXPECT_FALSE(t.take("stop").refused);
  t.sequence = 1;
  const StationMessage m = t.take("heartbeat");
  EXPECT_EQ(m.command, StationCommand::kHeartbeat);
  EXPECT_FALSE(m.refused);
}

}  // namespace
}  // namespace hesa

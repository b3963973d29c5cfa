#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>

#include "common/body.hpp"
#include "common/fault.hpp"
#include "common/mode.hpp"
#include "common/schema.hpp"
#include "common/spsc_queue.hpp"
#include "common/units.hpp"

namespace hesa {
namespace {

TEST(Units, DegreesRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(rad_to_deg(kPi / 2), 90.0);
  EXPECT_EQ(s_to_ns(1.5), 1'500'000'000);
  EXPECT_EQ(s_to_ns(-0.002), -2'000'000);
}

TEST(Body, DeviceNamesParse) {
  EXPECT_EQ(device_from_name("thigh_left"), DeviceId::kThighLeft);
  EXPECT_EQ(device_from_name("torso"), DeviceId::kTorso);
  EXPECT_FALSE(device_from_name("thigh").has_value());
  EXPECT_EQ(thigh_of(Side::kRight), DeviceId::kThighRight);
}

TEST(Fault, EveryBitHasAUniqueName) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kFaultBitCount; ++i) {
    const auto name = fault_name(static_cast<Fault>(1ull << i));
    ASSERT_FALSE(name.empty()) << "bit " << i;
    names.insert(std::string(name));
  }
  EXPECT_EQ(names.size(), kFaultBitCount);
  EXPECT_TRUE(fault_name(Fault::kNone).empty());
  EXPECT_TRUE(fault_name(static_cast<Fault>(3)).empty());
}

TEST(Fault, SetOperations) {
  FaultSet set;
  EXPECT_TRUE(set.none());
  set.set(Fault::kImuStale);
  set.set(Fault::kCanBusOff);
  EXPECT_TRUE(set.test(Fault::kImuStale));
  EXPECT_FALSE(set.test(Fault::kEmergencyStop));
  EXPECT_EQ(set.count(), 2);
  std::string joined;
  for_each_fault(set, [&](Fault f) { joined += std::string(fault_name(f)) + "|"; });
  EXPECT_EQ(joined, "imu_stale|can_bus_off|");
  set.clear(Fault::kImuStale);
  EXPECT_EQ(set.count(), 1);
}

// S14 / mode machine: the legal table, illegal transitions included.
TEST(Mode, TransitionTable) {
  const Mode all[] = {Mode::kBoot, Mode::kCalibrating, Mode::kStandby, Mode::kAssist,
                      Mode::kFault};
  int legal = 0;
  for (Mode from : all) {
    for (Mode to : all) {
      if (is_legal_transition(from, to)) ++legal;
    }
  }
  // boot→cal, cal→standby, standby→assist, standby→cal, assist→standby, fault→cal, 4×(x→fault)
  EXPECT_EQ(legal, 10);
  EXPECT_FALSE(is_legal_transition(Mode::kFault, Mode::kAssist));
  EXPECT_FALSE(is_legal_transition(Mode::kFault, Mode::kStandby));
  EXPECT_FALSE(is_legal_transition(Mode::kBoot, Mode::kAssist));
  EXPECT_FALSE(is_legal_transition(Mode::kCalibrating, Mode::kAssist));
  EXPECT_FALSE(is_legal_transition(Mode::kFault, Mode::kFault));
  EXPECT_TRUE(is_legal_transition(Mode::kAssist, Mode::kFault));
}

TEST(SpscQueue, FifoAndFull) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
}

TEST(SpscQueue, TwoThreadsKeepOrder) {
  SpscQueue<std::uint64_t, 64> q;
  constexpr std::uint64_t kCount = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (q.try_push(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t v = 0;
  while (expected < kCount) {
    if (q.try_pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(q.size(), 0u);
}

TEST(Schema, DefaultsAppliedAndSafetyRequired) {
  double torque_max_nm = 0.0;
  double ramp_s = 0.0;
  schema::Section root;
  auto& safety = root.section("safety", "limits");
  safety.safety_real("torque_max_nm", torque_max_nm, 0.0, 60.0, "S1");
  safety.real("ramp_time_s", ramp_s, 0.5, 5.0, "S5", 1.0);
  EXPECT_DOUBLE_EQ(ramp_s, 1.0);
  const auto* f = root.find_section("safety")->find_field("torque_max_nm");
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(f->required);
  EXPECT_TRUE(f->safety);
  EXPECT_FALSE(f->default_number.has_value());
  EXPECT_THROW(safety.real("ramp_time_s", ramp_s, 0.0, 1.0, "dup", 0.5), std::logic_error);
  EXPECT_THROW(safety.real("bad_range_s", ramp_s, 1.0, 1.0, "empty", 1.0), std::logic_error);
}

}  // namespace
}  // namespace hesa

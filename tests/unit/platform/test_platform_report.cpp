// hesa run's platform check: what it reports and, for real devices only, what it refuses and
// the fix it names.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "apps/support/platform_report.hpp"

namespace hesa {
namespace {

/// A machine that grants everything, with real yIMUs and drives on a 1 Mbit/s CAN bus.
PlatformFacts good_real_machine() {
  PlatformFacts f;
  f.kernel = "6.1.0-rt-arm64 #1 SMP PREEMPT_RT";
  f.preempt_rt = true;
  f.fifo = true;
  f.memory_locked = true;
  f.real_imus = true;
  f.real_drives = true;
  f.can_interface = "can0";
  f.can.exists = true;
  f.can.up = true;
  f.can.kind = "can";
  f.can.bitrate_bps = kDriveCanBitrateBps;
  f.can.has_state = true;
  f.can.state = kCanStateErrorActive;
  return f;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(PlatformCheck, GoodRealMachineIsNotRefused) {
  EXPECT_TRUE(platform_refusals(good_real_machine()).empty());
}

TEST(PlatformCheck, SimulatedDevicesAreNeverRefused) {
  PlatformFacts f;  // nothing granted, nothing up
  f.fifo_note = "Operation not permitted";
  f.realtime_requested = true;
  EXPECT_TRUE(platform_refusals(f).empty());
  f.realtime_requested = false;
  EXPECT_TRUE(platform_refusals(f).empty());
  const std::string text = describe_platform(f);
  EXPECT_NE(text.find("not PREEMPT_RT"), std::string::npos) << text;
  EXPECT_NE(text.find("preconditions reported, not enforced"), std::string::npos) << text;
}

TEST(PlatformCheck, RealDevicesWithoutSchedFifoAreRefusedNamingTheFix) {
  PlatformFacts f = good_real_machine();
  f.real_drives = false;
  f.fifo = false;
  f.fifo_note = "Operation not permitted; RLIMIT_RTPRIO 0, priority 80 needed";
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("SCHED_FIFO"), std::string::npos) << r[0];
  EXPECT_NE(r[0].find("RLIMIT_RTPRIO 0"), std::string::npos) << r[0];
  EXPECT_NE(r[0].find("LimitRTPRIO=90 in hesa.service"), std::string::npos) << r[0];
  EXPECT_NE(describe_platform(f).find("SCHED_FIFO priority 80: refused"), std::string::npos);
}

TEST(PlatformCheck, RealDevicesWithoutMemoryLockingAreRefusedNamingTheFix) {
  PlatformFacts f = good_real_machine();
  f.memory_locked = false;
  f.memory_note = "Cannot allocate memory; RLIMIT_MEMLOCK 8388608 bytes";
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("LimitMEMLOCK=infinity"), std::string::npos) << r[0];
}

TEST(PlatformCheck, NoRealtimeWithRealDevicesIsRefused) {
  PlatformFacts f = good_real_machine();
  f.realtime_requested = false;
  f.fifo = false;
  f.memory_locked = false;
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("drop --no-realtime"), std::string::npos) << r[0];
}

TEST(PlatformCheck, MissingPreemptRtIsReportedNotRefused) {
  PlatformFacts f = good_real_machine();
  f.preempt_rt = false;
  EXPECT_TRUE(platform_refusals(f).empty());
  EXPECT_NE(describe_platform(f).find("not PREEMPT_RT"), std::string::npos);
}

TEST(PlatformCheck, CanInterfaceDownIsRefusedWithTheBringUpCommand) {
  PlatformFacts f = good_real_machine();
  f.can.up = false;
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("actuators.can_interface: can0: the interface is down"), std::string::npos);
  EXPECT_NE(r[0].find("`ip link set can0 up type can bitrate 1000000`"), std::string::npos) << r[0];
}

TEST(PlatformCheck, MissingCanInterfaceIsRefused) {
  PlatformFacts f = good_real_machine();
  f.can = CanLinkInfo{};
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("no such interface"), std::string::npos) << r[0];
}

TEST(PlatformCheck, WrongBitrateIsRefusedWithTheDrivesBitrate) {
  PlatformFacts f = good_real_machine();
  f.can.bitrate_bps = 500'000;
  const auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("bitrate 500000 bit/s, the drives use 1000000"), std::string::npos) << r[0];
  EXPECT_NE(r[0].find("`ip link set can0 down` then `ip link set can0 up type can bitrate"),
            std::string::npos)
      << r[0];
  EXPECT_NE(describe_platform(f).find("can0: can, up, 500000 bit/s, error-active"),
            std::string::npos)
      << describe_platform(f);
}

TEST(PlatformCheck, BusOffAndErrorPassiveAreRefusedErrorWarningIsNot) {
  PlatformFacts f = good_real_machine();
  f.can.state = kCanStateBusOff;
  auto r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("the controller is bus-off"), std::string::npos) << r[0];
  f.can.state = kCanStateErrorPassive;
  r = platform_refusals(f);
  ASSERT_EQ(r.size(), 1u) << joined(r);
  EXPECT_NE(r[0].find("error-passive"), std::string::npos) << r[0];
  f.can.state = kCanStateStopped;
  EXPECT_EQ(platform_refusals(f).size(), 1u);
  f.can.state = kCanStateErrorWarning;
  EXPECT_TRUE(platform_refusals(f).empty());
}

TEST(PlatformCheck, VirtualCanBusHasNoBitrateToCheck) {
  PlatformFacts f = good_real_machine();
  f.can.kind = "vcan";
  f.can.bitrate_bps = 0;
  f.can.has_state = false;
  EXPECT_TRUE(platform_refusals(f).empty());
  EXPECT_NE(describe_platform(f).find("a virtual bus"), std::string::npos);
}

TEST(PlatformCheck, EveryMissingPreconditionIsListed) {
  PlatformFacts f = good_real_machine();
  f.fifo = false;
  f.memory_locked = false;
  f.can.bitrate_bps = 250'000;
  f.can.state = kCanStateBusOff;
  EXPECT_EQ(platform_refusals(f).size(), 4u) << joined(platform_refusals(f));
}

TEST(PlatformCheck, ReadsThisMachineWithSimulatedDevices) {
  HesaConfig config;  // defaults: no devices, no drives
  RunOptions options;
  options.cpu = 0;
  // No SCHED_FIFO / mlockall probe here (under emulation mlockall would lock the emulator's
  // whole translation buffer): tests/integration/run/platform_check.sh runs the probes.
  options.realtime = false;
  const PlatformFacts f = read_platform(config, options);
  EXPECT_FALSE(f.kernel.empty());
  EXPECT_FALSE(f.real_imus);
  EXPECT_FALSE(f.real_drives);
  EXPECT_FALSE(f.realtime_requested);
  EXPECT_EQ(f.cpu, 0);
  EXPECT_TRUE(platform_refusals(f).empty());
  const std::string text = describe_platform(f);
  EXPECT_NE(text.find("control thread on CPU 0"), std::string::npos) << text;
  EXPECT_NE(text.find("not requested (--no-realtime)"), std::string::npos) << text;
}

}  // namespace
}  // namespace hesa

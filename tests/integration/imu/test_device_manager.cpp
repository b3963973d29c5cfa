// The device manager end to end: two serial yIMUs on ptys and one i2c yIMU whose bus does not
// exist; samples come out of the per-device queues, health says who is alive.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "drivers/imu/device_manager.hpp"
#include "drivers/imu/pty_device.hpp"
#include "tests/integration/imu/stream_plan.hpp"

namespace hesa::imu {
namespace {

template <typename Pred>
bool wait_for(Pred pred, double deadline_s = 30.0) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(deadline_s));
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(DeviceManager, SerialDevicesDeliverAndAMissingI2cBusIsReported) {
  char tmpl[] = "/tmp/hesa_imu_mgr_XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  PtyDevice left;
  PtyDevice right;
  left.plug(dir + "/left", 1000000);
  right.plug(dir + "/right", 1000000);

  DeviceManager m;
  m.add_serial(DeviceId::kThighLeft, {dir + "/left", 1000000, 1, 5, 10, true});
  m.add_serial(DeviceId::kThighRight, {dir + "/right", 1000000, 2, 5, 10, true});
  I2cDeviceConfig i2c;
  i2c.bus = dir + "/no-such-i2c-bus";
  m.add_i2c(DeviceId::kTorso, i2c);
  EXPECT_THROW(m.add_serial(DeviceId::kTorso, {dir + "/x", 921600, -1, 5, 10, true}),
               std::invalid_argument);
  EXPECT_EQ(m.count(), 3u);
  EXPECT_EQ(m.describe(DeviceId::kThighLeft), "serial " + dir + "/left at 1000000 baud");
  EXPECT_EQ(m.describe(DeviceId::kTorso), "i2c " + dir + "/no-such-i2c-bus 0x68+0x69");
  m.start();
  ASSERT_TRUE(wait_for([&] {
    return m.health(DeviceId::kThighLeft, 0).connects == 1 &&
           m.health(DeviceId::kThighRight, 0).connects == 1;
  }));

  std::vector<std::uint8_t> bytes;
  std::mt19937_64 rng(1);
  testing::StreamPlan plan;
  plan.slots.assign(500, testing::Slot::kGood);
  testing::append_slots(plan, 1, 0, 500, rng, bytes);
  ASSERT_EQ(left.write(bytes).bytes, bytes.size());
  bytes.clear();
  testing::append_slots(plan, 2, 0, 300, rng, bytes);
  testing::append_slots(plan, 1, 300, 310, rng, bytes);  // another device's id: dropped
  ASSERT_EQ(right.write(bytes).bytes, bytes.size());

  std::size_t got_left = 0;
  std::size_t got_right = 0;
  DeviceSample s;
  ASSERT_TRUE(wait_for([&] {
    while (m.pop(DeviceId::kThighLeft, s)) {
      EXPECT_EQ(s.device, DeviceId::kThighLeft);
      EXPECT_EQ(s.seq, got_left);
      ++got_left;
    }
    while (m.pop(DeviceId::kThighRight, s)) {
      EXPECT_EQ(s.device, DeviceId::kThighRight);
      ++got_right;
    }
    return got_left == 500 && got_right == 300 &&
           m.health(DeviceId::kThighRight, 0).wrong_device == 10;
  })) << got_left
      << " " << got_right;
  EXPECT_FALSE(m.pop(DeviceId::kTorso, s));
  ASSERT_TRUE(wait_for([&] { return !m.last_error(DeviceId::kTorso).empty(); }));
  EXPECT_NE(m.last_error(DeviceId::kTorso).find("cannot open " + dir + "/no-such-i2c-bus"),
            std::string::npos)
      << m.last_error(DeviceId::kTorso);

  const std::int64_t now = monotonic_now_ns();
  const DeviceHealth hl = m.health(DeviceId::kThighLeft, now);
  EXPECT_TRUE(hl.connected);
  EXPECT_EQ(hl.samples, 500u);
  EXPECT_EQ(hl.lost, 0u);
  EXPECT_GE(hl.last_sample_age_ns, 0);
  const DeviceHealth ht = m.health(DeviceId::kTorso, now);
  EXPECT_FALSE(ht.connected);
  EXPECT_EQ(ht.samples, 0u);
  EXPECT_EQ(ht.last_sample_age_ns, -1);

  left.unplug();
  ASSERT_TRUE(wait_for([&] { return m.health(DeviceId::kThighLeft, 0).disconnects == 1; }));
  EXPECT_FALSE(m.health(DeviceId::kThighLeft, 0).connected);
  EXPECT_TRUE(m.health(DeviceId::kThighRight, 0).connected);  // the others keep going
  m.stop();
  right.unplug();
  ::rmdir(dir.c_str());
}

TEST(DeviceManager, RefusesBadConfigurationsWithTheKeyName) {
  DeviceManager m;
  try {
    m.add_serial(DeviceId::kTorso, {"/dev/ttyUSB0", 123456, -1, 5, 10, true});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("devices.torso.serial_baud_rate_bps = 123456"),
              std::string::npos)
        << e.what();
  }
  I2cDeviceConfig bad;
  bad.chip.accel_range_g = 5;
  try {
    m.add_i2c(DeviceId::kThighLeft, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("devices.thigh_left: accel_range_g = 5"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hesa::imu

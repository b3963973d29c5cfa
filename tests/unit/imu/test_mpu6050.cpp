// The MPU-6050 driver and the i2c sampler against an in-memory register file.
#include <gtest/gtest.h>

#include "drivers/imu/i2c_sampler.hpp"
#include "drivers/imu/mpu6050.hpp"
#include "drivers/imu/mpu6050_registers.hpp"
#include "tests/unit/imu/fake_i2c_bus.hpp"

namespace hesa::imu {
namespace {

using testing::FakeI2cBus;

TEST(Mpu6050, InitialiseWritesTheConfiguredRegisters) {
  FakeI2cBus bus;
  auto& chip = bus.add_mpu6050(0x68);
  Mpu6050Config cfg;
  cfg.accel_range_g = 8;
  cfg.gyro_range_dps = 1000;
  cfg.dlpf_cfg = 3;
  cfg.sample_rate_divider = 4;
  cfg.clock_source = 1;
  Mpu6050 mpu(bus, 0x68, cfg);
  EXPECT_EQ(mpu.initialise(), "");
  EXPECT_EQ(chip.regs[0x6B], 0x01);  // awake (sleep bit cleared), PLL with gyro X
  EXPECT_EQ(chip.regs[0x19], 4);
  EXPECT_EQ(chip.regs[0x1A], 3);
  EXPECT_EQ(chip.regs[0x1B], 2 << 3);
  EXPECT_EQ(chip.regs[0x1C], 2 << 3);
  ASSERT_EQ(bus.writes.size(), 5u);
  EXPECT_EQ(bus.writes.front().first, 0x6B);  // wake first
}

TEST(Mpu6050, EveryRangeMapsToItsSelectBits) {
  const std::pair<int, int> accel[] = {{2, 0}, {4, 1}, {8, 2}, {16, 3}};
  const std::pair<int, int> gyro[] = {{250, 0}, {500, 1}, {1000, 2}, {2000, 3}};
  for (int k = 0; k < 4; ++k) {
    FakeI2cBus bus;
    auto& chip = bus.add_mpu6050(0x69);
    Mpu6050Config cfg;
    cfg.accel_range_g = accel[k].first;
    cfg.gyro_range_dps = gyro[k].first;
    Mpu6050 mpu(bus, 0x69, cfg);
    ASSERT_EQ(mpu.initialise(), "");
    EXPECT_EQ(chip.regs[0x1C], accel[k].second << 3);
    EXPECT_EQ(chip.regs[0x1B], gyro[k].second << 3);
  }
  EXPECT_DOUBLE_EQ(mpu6050::accel_lsb_per_g(4), 8192.0);
  EXPECT_DOUBLE_EQ(mpu6050::accel_lsb_per_g(16), 2048.0);
  EXPECT_NEAR(mpu6050::gyro_lsb_per_dps(250), 131.0, 0.1);
  EXPECT_NEAR(mpu6050::gyro_lsb_per_dps(2000), 16.4, 0.02);
  EXPECT_DOUBLE_EQ(mpu6050::temperature_c(-521.0 + 0.0), -521.0 / 340.0 + 36.53);
  EXPECT_DOUBLE_EQ(mpu6050::sample_rate_hz(0, 7), 1000.0);
  EXPECT_DOUBLE_EQ(mpu6050::sample_rate_hz(1, 0), 1000.0);
  EXPECT_DOUBLE_EQ(mpu6050::sample_rate_hz(3, 4), 200.0);
}

TEST(Mpu6050, WrongWhoAmIIsRefusedWithAMessage) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68).regs[0x75] = 0x70;
  Mpu6050 mpu(bus, 0x68, {});
  const std::string msg = mpu.initialise();
  EXPECT_NE(msg.find("WHO_AM_I (0x75) reads 0x70, expected 0x68"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0x68 on fake-i2c"), std::string::npos) << msg;
  EXPECT_TRUE(bus.writes.empty());  // nothing configured on a chip that is not an MPU-6050
}

TEST(Mpu6050, AbsentChipIsRefusedWithAMessage) {
  FakeI2cBus bus;
  Mpu6050 mpu(bus, 0x69, {});
  const std::string msg = mpu.initialise();
  EXPECT_NE(msg.find("reading WHO_AM_I (0x75) failed"), std::string::npos) << msg;
}

TEST(Mpu6050, ReadBackMismatchIsReported) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68).read_only.push_back(0x1C);
  Mpu6050 mpu(bus, 0x68, {});
  const std::string msg = mpu.initialise();
  EXPECT_NE(msg.find("ACCEL_CONFIG (0x1C) reads back 0x00 after writing 0x08"), std::string::npos)
      << msg;
}

TEST(Mpu6050, InvalidConfigIsRefusedBeforeTouchingTheBus) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  Mpu6050Config cfg;
  cfg.accel_range_g = 3;
  Mpu6050 mpu(bus, 0x68, cfg);
  const std::string msg = mpu.initialise();
  EXPECT_NE(msg.find("accel_range_g = 3: must be 2, 4, 8 or 16"), std::string::npos) << msg;
  EXPECT_EQ(bus.transfers, 0);
  cfg = {};
  cfg.gyro_range_dps = 300;
  EXPECT_NE(validate(cfg).find("gyro_range_dps"), std::string::npos);
  cfg = {};
  cfg.dlpf_cfg = 7;
  EXPECT_NE(validate(cfg).find("dlpf_cfg"), std::string::npos);
}

TEST(Mpu6050, BurstIsBigEndianFromAccelXoutH) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  bus.set_burst(0x68, {1, -1, 16384, -521, 32767, -32768, 0});
  Mpu6050 mpu(bus, 0x68, {});
  ASSERT_EQ(mpu.initialise(), "");
  ChipRaw raw;
  std::uint32_t failed = 0;
  ASSERT_EQ(mpu.read(raw, failed), 0);
  EXPECT_EQ(raw.accel, (std::array<std::int16_t, 3>{1, -1, 16384}));
  EXPECT_EQ(raw.temperature, -521);
  EXPECT_EQ(raw.gyro, (std::array<std::int16_t, 3>{32767, -32768, 0}));
  EXPECT_EQ(failed, 0u);
}

TEST(Mpu6050, RetriesABusErrorThenGivesUp) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  Mpu6050Config cfg;
  cfg.retries = 2;
  Mpu6050 mpu(bus, 0x68, cfg);
  ASSERT_EQ(mpu.initialise(), "");
  ChipRaw raw;
  std::uint32_t failed = 0;
  bus.fail_next = 2;
  EXPECT_EQ(mpu.read(raw, failed), 0);
  EXPECT_EQ(failed, 2u);
  bus.fail_next = 3;
  EXPECT_EQ(mpu.read(raw, failed), EREMOTEIO);
  EXPECT_EQ(failed, 5u);
}

I2cDeviceConfig dual_config() {
  I2cDeviceConfig c;
  c.bus = "fake";
  c.stale_after_failures = 3;
  return c;
}

TEST(I2cSampler, BothChipsOneSampleStampedWithTheBurstTime) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  bus.add_mpu6050(0x69);
  bus.set_burst(0x68, {0, 0, 8192, 0, 131, -131, 1});
  bus.set_burst(0x69, {0, 0, -8192, 340, -131, 131, -1});
  I2cSampler sampler(bus, dual_config(), DeviceId::kThighRight);
  ASSERT_EQ(sampler.initialise(), "");
  DeviceSample s;
  ASSERT_EQ(sampler.sample(5'000'000, s), SampleResult::kSample);
  EXPECT_EQ(s.stamp_ns, 5'000'000);
  EXPECT_EQ(s.device, DeviceId::kThighRight);
  EXPECT_EQ(s.seq, 0);
  EXPECT_TRUE(s.has_chip2);
  EXPECT_EQ(s.chip1.accel[2], 8192.0);
  EXPECT_EQ(s.chip2.accel[2], -8192.0);
  EXPECT_EQ(s.chip2.temperature, 340.0);
  ASSERT_EQ(sampler.sample(6'000'000, s), SampleResult::kSample);
  EXPECT_EQ(s.seq, 1);
}

TEST(I2cSampler, FailuresAreLostSamplesThenTheDeviceIsLostAndRecovers) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  bus.add_mpu6050(0x69);
  I2cSampler sampler(bus, dual_config(), DeviceId::kTorso);
  ASSERT_EQ(sampler.initialise(), "");
  DeviceSample s;
  ASSERT_EQ(sampler.sample(1, s), SampleResult::kSample);
  EXPECT_EQ(s.seq, 0);
  bus.fail_all = true;
  EXPECT_EQ(sampler.sample(2, s), SampleResult::kFailed);
  EXPECT_EQ(sampler.sample(3, s), SampleResult::kFailed);
  EXPECT_EQ(sampler.sample(4, s), SampleResult::kLost);  // 3rd consecutive failure
  EXPECT_FALSE(sampler.initialised());
  EXPECT_EQ(sampler.failed_transfers(), 3u * 3u);  // 1 try + 2 retries each, chip 1 only
  EXPECT_EQ(sampler.last_errno(), EREMOTEIO);
  EXPECT_NE(sampler.initialise(), "");  // still failing
  bus.fail_all = false;
  ASSERT_EQ(sampler.initialise(), "");
  ASSERT_EQ(sampler.sample(5, s), SampleResult::kSample);
  EXPECT_EQ(s.seq, 4);  // seq 1..3 were the failed periods: a gap of 3 lost samples
}

TEST(I2cSampler, SkippedPeriodsAdvanceTheSequence) {
  FakeI2cBus bus;
  bus.add_mpu6050(0x68);
  I2cDeviceConfig cfg = dual_config();
  cfg.chip2_address = -1;
  I2cSampler sampler(bus, cfg, DeviceId::kTorso);
  ASSERT_EQ(sampler.initialise(), "");
  DeviceSample s;
  sampler.sample(0, s);
  sampler.skip(3);
  ASSERT_EQ(sampler.sample(4, s), SampleResult::kSample);
  EXPECT_EQ(s.seq, 4);
  EXPECT_FALSE(s.has_chip2);
}

TEST(I2cSampler, ConfigValidation) {
  I2cDeviceConfig c;
  EXPECT_EQ(validate(c), "");
  c.chip2_address = 0x68;
  EXPECT_NE(validate(c).find("chip2_address"), std::string::npos);
  c = {};
  c.sample_rate_hz = 2000.0;  // DLPF on: the chips output 1 kHz
  EXPECT_NE(validate(c).find("at most the chips' output rate 1000"), std::string::npos)
      << validate(c);
  c.chip.dlpf_cfg = 0;
  EXPECT_EQ(validate(c), "");
}

}  // namespace
}  // namespace hesa::imu

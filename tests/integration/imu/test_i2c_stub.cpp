// The MPU-6050 driver against the kernel's i2c-stub through /dev/i2c-N: run inside the guest
// kernel by scripts/guest/run-in-uml.sh (i2c-dev, i2c-stub chip_addr=0x68,0x69). The
// stub emulates SMBus register chips (256 byte registers each, SMBus byte/word and I2C block
// transfers), so the registers are filled through i2c-dev first, then read through the driver.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "drivers/imu/device_manager.hpp"
#include "drivers/imu/i2c_sampler.hpp"
#include "drivers/imu/linux_i2c_bus.hpp"
#include "drivers/imu/mpu6050.hpp"
#include "drivers/imu/mpu6050_registers.hpp"

namespace hesa::imu {
namespace {

/// /dev/i2c-N of the adapter named "SMBus stub driver", or "".
std::string stub_bus() {
  for (int n = 0; n < 16; ++n) {
    std::ifstream name("/sys/class/i2c-dev/i2c-" + std::to_string(n) + "/name");
    std::string line;
    if (name && std::getline(name, line) && line == "SMBus stub driver") {
      return "/dev/i2c-" + std::to_string(n);
    }
  }
  return "";
}

void fill_chip(LinuxI2cBus& bus, std::uint8_t address, std::uint8_t who_am_i,
               const std::array<std::int16_t, 7>& burst) {
  ASSERT_EQ(bus.write_register(address, mpu6050::kWhoAmI, who_am_i), 0);
  // Power-on values (register map rev 4.2): asleep, everything else 0. The stub keeps its
  // registers between tests, so every test starts from these.
  ASSERT_EQ(bus.write_register(address, mpu6050::kPwrMgmt1, 0x40), 0);
  for (std::uint8_t reg :
       {mpu6050::kSmplrtDiv, mpu6050::kConfig, mpu6050::kGyroConfig, mpu6050::kAccelConfig}) {
    ASSERT_EQ(bus.write_register(address, reg, 0x00), 0);
  }
  for (std::size_t i = 0; i < 7; ++i) {
    const auto u = static_cast<std::uint16_t>(burst[i]);
    ASSERT_EQ(bus.write_register(address, static_cast<std::uint8_t>(0x3B + 2 * i),
                                 static_cast<std::uint8_t>(u >> 8)),
              0);
    ASSERT_EQ(bus.write_register(address, static_cast<std::uint8_t>(0x3C + 2 * i),
                                 static_cast<std::uint8_t>(u & 0xFF)),
              0);
  }
}

constexpr std::array<std::int16_t, 7> kChip1 = {-8192, 8192, 4096, -521, 6550, -131, 32767};
constexpr std::array<std::int16_t, 7> kChip2 = {-8192, -8192, -4096, 340, 6550, 131, -32768};

class I2cStub : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = stub_bus();
    ASSERT_FALSE(path_.empty()) << "no i2c-stub adapter: run this binary through "
                                   "scripts/guest/run-in-uml.sh (ctest -R imu_i2c_stub_in_uml)";
    ASSERT_EQ(bus_.open(path_), 0);
    fill_chip(bus_, 0x68, 0x68, kChip1);
    fill_chip(bus_, 0x69, 0x68, kChip2);
  }
  std::string path_;
  LinuxI2cBus bus_;
};

TEST_F(I2cStub, InitialiseConfiguresTheRegistersAndReadsThemBack) {
  EXPECT_FALSE(bus_.plain_i2c());  // the stub is SMBus-only: the I2C block path is used
  Mpu6050Config cfg;
  cfg.accel_range_g = 4;
  cfg.gyro_range_dps = 500;
  cfg.dlpf_cfg = 2;
  cfg.sample_rate_divider = 1;
  Mpu6050 chip(bus_, 0x68, cfg);
  ASSERT_EQ(chip.initialise(), "");
  std::uint8_t v = 0;
  ASSERT_EQ(bus_.read_register(0x68, mpu6050::kPwrMgmt1, v), 0);
  EXPECT_EQ(v, 0x01);
  ASSERT_EQ(bus_.read_register(0x68, mpu6050::kSmplrtDiv, v), 0);
  EXPECT_EQ(v, 1);
  ASSERT_EQ(bus_.read_register(0x68, mpu6050::kConfig, v), 0);
  EXPECT_EQ(v, 2);
  ASSERT_EQ(bus_.read_register(0x68, mpu6050::kGyroConfig, v), 0);
  EXPECT_EQ(v, 0x08);
  ASSERT_EQ(bus_.read_register(0x68, mpu6050::kAccelConfig, v), 0);
  EXPECT_EQ(v, 0x08);
}

TEST_F(I2cStub, BurstReadAndScaling) {
  Mpu6050 chip(bus_, 0x68, {});
  ASSERT_EQ(chip.initialise(), "");
  ChipRaw raw;
  std::uint32_t failed = 0;
  ASSERT_EQ(chip.read(raw, failed), 0);
  EXPECT_EQ(failed, 0u);
  EXPECT_EQ(raw.accel, (std::array<std::int16_t, 3>{-8192, 8192, 4096}));
  EXPECT_EQ(raw.temperature, -521);
  EXPECT_EQ(raw.gyro, (std::array<std::int16_t, 3>{6550, -131, 32767}));
  // ±4 g: 8192 LSB/g; ±500 °/s: 65.536 LSB/(°/s).
  const double g = mpu6050::accel_lsb_per_g(4);
  EXPECT_DOUBLE_EQ(raw.accel[0] / g, -1.0);
  EXPECT_DOUBLE_EQ(raw.accel[2] / g, 0.5);
  EXPECT_NEAR(raw.gyro[0] / mpu6050::gyro_lsb_per_dps(500), 99.95, 0.01);
  EXPECT_NEAR(mpu6050::temperature_c(raw.temperature), 35.0, 0.01);
  // Force the SMBus path explicitly too (the same on this SMBus-only adapter).
  bus_.force_smbus(true);
  ChipRaw again;
  ASSERT_EQ(chip.read(again, failed), 0);
  EXPECT_EQ(again, raw);
}

TEST_F(I2cStub, BothChipsOfOneDevice) {
  I2cDeviceConfig cfg;
  cfg.bus = path_;
  I2cSampler sampler(bus_, cfg, DeviceId::kThighLeft);
  ASSERT_EQ(sampler.initialise(), "");
  DeviceSample s;
  ASSERT_EQ(sampler.sample(123, s), SampleResult::kSample);
  EXPECT_TRUE(s.has_chip2);
  EXPECT_EQ(s.chip1.accel[1], 8192.0);
  EXPECT_EQ(s.chip2.accel[1], -8192.0);
  EXPECT_EQ(s.chip2.temperature, 340.0);
  EXPECT_EQ(s.chip2.gyro[2], -32768.0);
}

TEST_F(I2cStub, WrongWhoAmIIsRefused) {
  ASSERT_EQ(bus_.write_register(0x69, mpu6050::kWhoAmI, 0x70), 0);
  Mpu6050 chip(bus_, 0x69, {});
  const std::string msg = chip.initialise();
  EXPECT_NE(msg.find("WHO_AM_I (0x75) reads 0x70, expected 0x68"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path_), std::string::npos) << msg;
  std::uint8_t v = 0xFF;
  ASSERT_EQ(bus_.read_register(0x69, mpu6050::kPwrMgmt1, v), 0);
  EXPECT_EQ(
      v, 0x40);  // untouched (still asleep): nothing was written to a chip that is not an MPU-6050
}

TEST_F(I2cStub, AbsentAddressIsRefused) {
  Mpu6050 chip(bus_, 0x6A, {});
  const std::string msg = chip.initialise();
  EXPECT_NE(msg.find("reading WHO_AM_I (0x75) failed"), std::string::npos) << msg;
}

TEST_F(I2cStub, ReaderThreadDeliversSamplesThroughTheManager) {
  DeviceManager m;
  I2cDeviceConfig cfg;
  cfg.bus = path_;
  cfg.sample_rate_hz = 200.0;
  m.add_i2c(DeviceId::kTorso, cfg);
  m.start();
  std::vector<DeviceSample> got;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  DeviceSample s;
  while (got.size() < 20 && std::chrono::steady_clock::now() < until) {
    if (m.pop(DeviceId::kTorso, s)) {
      got.push_back(s);
    } else {
      std::this_thread::yield();
    }
  }
  m.stop();
  ASSERT_EQ(got.size(), 20u) << m.last_error(DeviceId::kTorso);
  const DeviceHealth h = m.health(DeviceId::kTorso, got.back().stamp_ns);
  EXPECT_EQ(h.connects, 1u);
  EXPECT_EQ(h.read_errors, 0u);
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_GT(got[i].stamp_ns, got[i - 1].stamp_ns);
    // the sequence advances by 1 per period, more when the guest woke late (counted as lost)
    EXPECT_GE(static_cast<std::uint16_t>(got[i].seq - got[i - 1].seq), 1);
  }
  EXPECT_EQ(got.back().chip1.gyro[2], 32767.0);
  EXPECT_EQ(got.back().chip2.accel[2], -4096.0);
}

TEST_F(I2cStub, BurstReadRateIsReported) {
  // Not a timed assertion: the rate is printed for BENCHMARKS.md; the test checks the reads.
  Mpu6050 chip(bus_, 0x68, {});
  ASSERT_EQ(chip.initialise(), "");
  constexpr int kReads = 5000;
  ChipRaw raw;
  std::uint32_t failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kReads; ++i) ASSERT_EQ(chip.read(raw, failed), 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(failed, 0u);
  EXPECT_EQ(raw.gyro[2], 32767);
  std::printf("i2c-stub (UML guest): %d 14-byte SMBus I2C-block bursts in %.3f s = %.0f bursts/s\n",
              kReads, s, kReads / s);
}

}  // namespace
}  // namespace hesa::imu

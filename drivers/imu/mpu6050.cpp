#include "drivers/imu/mpu6050.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <tuple>

#include "drivers/imu/mpu6050_registers.hpp"

namespace hesa::imu {
namespace {
std::string hex(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v);
  return buf;
}
}  // namespace

std::string validate(const Mpu6050Config& c) {
  if (!mpu6050::accel_fs_sel(c.accel_range_g)) {
    return "accel_range_g = " + std::to_string(c.accel_range_g) + ": must be 2, 4, 8 or 16";
  }
  if (!mpu6050::gyro_fs_sel(c.gyro_range_dps)) {
    return "gyro_range_dps = " + std::to_string(c.gyro_range_dps) +
           ": must be 250, 500, 1000 or 2000";
  }
  if (c.dlpf_cfg < 0 || c.dlpf_cfg > 6) {
    return "dlpf_cfg = " + std::to_string(c.dlpf_cfg) + ": must be 0..6";
  }
  if (c.sample_rate_divider < 0 || c.sample_rate_divider > 255) {
    return "sample_rate_divider = " + std::to_string(c.sample_rate_divider) + ": must be 0..255";
  }
  if (c.clock_source < 0 || c.clock_source > 5) {
    return "clock_source = " + std::to_string(c.clock_source) + ": must be 0..5";
  }
  if (c.retries < 0 || c.retries > 10) {
    return "retries = " + std::to_string(c.retries) + ": must be 0..10";
  }
  return "";
}

Mpu6050::Mpu6050(I2cBus& bus, std::uint8_t address, Mpu6050Config config)
    : bus_(bus), address_(address), config_(config) {}

std::string Mpu6050::where() const { return "MPU-6050 at " + hex(address_) + " on " + bus_.name(); }

std::string Mpu6050::write_checked(std::uint8_t reg, std::uint8_t value, const char* reg_name) {
  int e = 0;
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    e = bus_.write_register(address_, reg, value);
    if (e != 0) continue;
    std::uint8_t back = 0;
    e = bus_.read_register(address_, reg, back);
    if (e != 0) continue;
    if (back == value) return "";
    return where() + ": " + reg_name + " (" + hex(reg) + ") reads back " + hex(back) +
           " after writing " + hex(value) +
           "; check the wiring and that nothing else drives "
           "the chip";
  }
  return where() + ": writing " + reg_name + " (" + hex(reg) + ") failed: " + std::strerror(e) +
         "; check the wiring, the address (AD0) and the bus number";
}

std::string Mpu6050::initialise() {
  if (const std::string bad = validate(config_); !bad.empty()) return where() + ": " + bad;
  std::uint8_t who = 0;
  int e = 0;
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    e = bus_.read_register(address_, mpu6050::kWhoAmI, who);
    if (e == 0) break;
  }
  if (e != 0) {
    return where() + ": reading WHO_AM_I (0x75) failed: " + std::strerror(e) +
           "; is a chip at this address (i2cdetect) and the bus number right?";
  }
  if (who != mpu6050::kWhoAmIValue) {
    return where() + ": WHO_AM_I (0x75) reads " + hex(who) +
           ", expected 0x68; this is not an "
           "MPU-6050 (an MPU-6500 reads 0x70, an MPU-9250 0x71): fix the device or the address";
  }
  const auto clk = static_cast<std::uint8_t>(config_.clock_source & 0x07);  // sleep bit clear
  const auto div = static_cast<std::uint8_t>(config_.sample_rate_divider);
  const auto dlpf = static_cast<std::uint8_t>(config_.dlpf_cfg & 0x07);
  const auto gyro = static_cast<std::uint8_t>(*mpu6050::gyro_fs_sel(config_.gyro_range_dps) << 3);
  const auto accel = static_cast<std::uint8_t>(*mpu6050::accel_fs_sel(config_.accel_range_g) << 3);
  for (const auto& [reg, value, name] :
       {std::tuple{mpu6050::kPwrMgmt1, clk, "PWR_MGMT_1"},
        std::tuple{mpu6050::kSmplrtDiv, div, "SMPLRT_DIV"},
        std::tuple{mpu6050::kConfig, dlpf, "CONFIG"},
        std::tuple{mpu6050::kGyroConfig, gyro, "GYRO_CONFIG"},
        std::tuple{mpu6050::kAccelConfig, accel, "ACCEL_CONFIG"}}) {
    if (std::string bad = write_checked(reg, value, name); !bad.empty()) return bad;
  }
  return "";
}

int Mpu6050::read(ChipRaw& out, std::uint32_t& failed_attempts) {
  std::array<std::uint8_t, kChipBytes> bytes{};
  int e = 0;
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    e = bus_.read_registers(address_, mpu6050::kAccelXoutH, bytes);
    if (e == 0) {
      out = unpack_chip(bytes.data());
      return 0;
    }
    ++failed_attempts;
  }
  return e;
}

}  // namespace hesa::imu

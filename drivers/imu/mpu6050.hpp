// One MPU-6050 on an I2cBus: identification, configuration, and the 14-byte burst read with
// retries. No thread, no clock: the caller (I2cReader) schedules and stamps.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/imu/i2c_bus.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {

struct Mpu6050Config {
  int accel_range_g = 4;        ///< ±2, 4, 8 or 16 g (AFS_SEL)
  int gyro_range_dps = 500;     ///< ±250, 500, 1000 or 2000 °/s (FS_SEL)
  int dlpf_cfg = 1;             ///< CONFIG DLPF_CFG 0..6 (1: 188 Hz gyro bandwidth, 1 kHz output)
  int sample_rate_divider = 0;  ///< SMPLRT_DIV 0..255
  int clock_source = 1;         ///< PWR_MGMT_1 CLKSEL 0..5 (1: PLL with gyro X reference)
  int retries = 2;              ///< extra attempts of a failed transfer before giving up
};

/// Checks the values; returns "" or a message naming the field and the allowed values.
std::string validate(const Mpu6050Config& config);

class Mpu6050 {
 public:
  Mpu6050(I2cBus& bus, std::uint8_t address, Mpu6050Config config);

  /// WHO_AM_I, then PWR_MGMT_1 (wake, clock source), SMPLRT_DIV, CONFIG, GYRO_CONFIG,
  /// ACCEL_CONFIG, each written and read back. Returns "" or what failed, where (bus, address,
  /// register) and what to do.
  std::string initialise();

  /// One burst of 14 bytes from ACCEL_XOUT_H, retried up to config.retries times.
  /// 0 or the errno of the last attempt; `failed_attempts` counts every failed transfer.
  int read(ChipRaw& out, std::uint32_t& failed_attempts);

  std::uint8_t address() const noexcept { return address_; }
  const Mpu6050Config& config() const noexcept { return config_; }

 private:
  std::string where() const;
  std::string write_checked(std::uint8_t reg, std::uint8_t value, const char* reg_name);

  I2cBus& bus_;
  std::uint8_t address_;
  Mpu6050Config config_;
};

}  // namespace hesa::imu

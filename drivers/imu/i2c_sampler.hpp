// One i2c yIMU device (chip 1 and optionally chip 2 on one bus) sampled on demand: the pure
// part of the i2c reader, with time injected, so it is tested against a fake bus without
// threads. Every call to sample() is one sample period: the sequence number advances even when
// the read fails, so failures show up as lost samples (S20), and `stale_after_failures`
// consecutive failures mark the device disconnected until initialise() succeeds again.
#pragma once

#include <cstdint>
#include <string>

#include "common/imu_sample.hpp"
#include "drivers/imu/i2c_bus.hpp"
#include "drivers/imu/mpu6050.hpp"

namespace hesa::imu {

struct I2cDeviceConfig {
  std::string bus = "/dev/i2c-1";
  int chip1_address = 0x68;        ///< the reference chip (AD0 low)
  int chip2_address = 0x69;        ///< the opposed chip (AD0 high); -1 for a single-chip device
  Mpu6050Config chip;              ///< both chips are configured alike
  double sample_rate_hz = 1000.0;  ///< host polling rate; at most the chips' output rate
  int stale_after_failures = 3;    ///< consecutive failed samples that mark the device lost
  double reinit_interval_s = 0.1;  ///< between re-initialisation attempts of a lost device
};

/// "" or what is wrong (field, value, allowed values).
std::string validate(const I2cDeviceConfig& config);

enum class SampleResult : std::uint8_t { kSample, kFailed, kLost };

class I2cSampler {
 public:
  I2cSampler(I2cBus& bus, const I2cDeviceConfig& config, DeviceId device);

  /// Identifies and configures the chip(s). "" on success, else the first chip's message.
  std::string initialise();
  bool initialised() const noexcept { return initialised_; }

  /// One period: burst-reads chip 1 then chip 2 and stamps the sample with `now_ns` (the host
  /// time the burst started). kFailed: no sample this period; kLost: this failure made the
  /// device lost (call initialise() again).
  SampleResult sample(std::int64_t now_ns, DeviceSample& out);

  /// Counts `periods` sample periods that were never attempted (the thread woke late).
  void skip(std::uint32_t periods) noexcept { seq_ = static_cast<std::uint16_t>(seq_ + periods); }

  std::uint64_t failed_transfers() const noexcept { return failed_transfers_; }
  std::uint64_t failed_samples() const noexcept { return failed_samples_; }
  int last_errno() const noexcept { return last_errno_; }

 private:
  I2cDeviceConfig config_;
  DeviceId device_;
  Mpu6050 chip1_;
  Mpu6050 chip2_;
  bool initialised_ = false;
  std::uint16_t seq_ = 0;
  int consecutive_failures_ = 0;
  std::uint64_t failed_transfers_ = 0;
  std::uint64_t failed_samples_ = 0;
  int last_errno_ = 0;
};

}  // namespace hesa::imu

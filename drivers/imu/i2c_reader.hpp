// One i2c yIMU device on Linux i2c-dev: a reader thread that wakes at sample_rate_hz
// (clock_nanosleep, absolute), burst-reads the chip(s), stamps each sample with the host
// monotonic time of the burst and pushes it into the device's SPSC queue. Bus errors are
// retried (Mpu6050Config::retries); a device that keeps failing is marked disconnected and
// re-initialised (WHO_AM_I and configuration again) every reinit_interval_s.
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <thread>

#include "drivers/imu/device_health.hpp"
#include "drivers/imu/i2c_sampler.hpp"

namespace hesa::imu {

class I2cReader {
 public:
  I2cReader(I2cDeviceConfig config, DeviceChannel& channel);
  ~I2cReader();
  I2cReader(const I2cReader&) = delete;
  I2cReader& operator=(const I2cReader&) = delete;

  void start();
  void stop() noexcept;
  /// The last initialisation failure ("" while healthy), for status displays.
  std::string last_error() const;

 private:
  void run() noexcept;

  I2cDeviceConfig config_;
  DeviceChannel& channel_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex error_mutex_;  ///< guards last_error_ (never taken on the control thread)
  std::string last_error_;
};

}  // namespace hesa::imu

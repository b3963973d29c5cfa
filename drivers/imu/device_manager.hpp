// The yIMU devices of one controller: one reader thread per device (serial or i2c), each
// pushing DeviceSamples into its own SPSC queue, drained by the control thread with pop().
// Per-device health (rate, gaps, CRC errors, last sample age) is readable from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "common/body.hpp"
#include "drivers/imu/device_health.hpp"
#include "drivers/imu/i2c_reader.hpp"
#include "drivers/imu/serial_reader.hpp"

namespace hesa::imu {

class DeviceManager {
 public:
  DeviceManager();
  ~DeviceManager();
  DeviceManager(const DeviceManager&) = delete;
  DeviceManager& operator=(const DeviceManager&) = delete;

  /// Before start(). Throws std::invalid_argument when the device is already added or the
  /// configuration is invalid (the message names the device and the field).
  void add_serial(DeviceId device, const SerialReaderConfig& config);
  void add_i2c(DeviceId device, const I2cDeviceConfig& config);

  void start();
  void stop() noexcept;

  bool has(DeviceId device) const noexcept { return slots_[index(device)].kind != Kind::kNone; }
  std::size_t count() const noexcept;

  /// The next sample of `device`; false when none is waiting. Control thread only. rt-safe.
  bool pop(DeviceId device, DeviceSample& out) noexcept {
    return slots_[index(device)].channel->queue.try_pop(out);
  }

  DeviceHealth health(DeviceId device, std::int64_t now_ns) const noexcept {
    return slots_[index(device)].channel->health.snapshot(now_ns);
  }
  /// "serial /dev/ttyUSB0 at 921600 baud", "i2c /dev/i2c-1 0x68+0x69", or "none".
  std::string describe(DeviceId device) const;
  /// The last initialisation error of an i2c device, or the last errno text of a serial one.
  std::string last_error(DeviceId device) const;

 private:
  enum class Kind : std::uint8_t { kNone, kSerial, kI2c };
  struct Slot {
    Kind kind = Kind::kNone;
    std::unique_ptr<DeviceChannel> channel;
    std::unique_ptr<SerialReader> serial;
    std::unique_ptr<I2cReader> i2c;
    std::string description;
  };
  Slot& fresh_slot(DeviceId device);
  std::array<Slot, kDeviceCount> slots_;
  bool running_ = false;
};

}  // namespace hesa::imu

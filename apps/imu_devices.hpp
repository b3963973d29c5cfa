// Shared by `hesa record` and `hesa imu status`: the configured real yIMU devices
// (devices.<name>.source: serial | i2c) added to a DeviceManager.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "drivers/imu/device_manager.hpp"

namespace hesa::app {

struct ImuSetup {
  std::vector<DeviceId> devices;    ///< the real devices added, in DeviceId order
  std::vector<DeviceId> simulated;  ///< present devices with source: simulated (not added)
  int accel_range_g = 0;            ///< common to all real devices (raw-log v1 has one range)
  int gyro_range_dps = 0;
};

/// Adds devices.<name> with source serial or i2c. Throws std::runtime_error naming the file and
/// key when no device is real or when the real devices' ranges differ.
inline ImuSetup add_configured_devices(const HesaConfig& c, const std::string& file,
                                       imu::DeviceManager& manager) {
  ImuSetup setup;
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    const auto id = static_cast<DeviceId>(i);
    const ImuDeviceConfig& d = c.devices[id];
    if (!d.present) continue;
    const std::string key = "devices." + std::string(device_name(id));
    if (d.source == ImuSource::kSimulated) {
      setup.simulated.push_back(id);
      continue;
    }
    const auto accel = static_cast<int>(d.accel_range_g);
    const auto gyro = static_cast<int>(d.gyro_range_dps);
    if (!setup.devices.empty() && (accel != setup.accel_range_g || gyro != setup.gyro_range_dps)) {
      throw std::runtime_error(file + ": " + key + ".accel_range_g/gyro_range_dps (" +
                               std::to_string(accel) + " g, " + std::to_string(gyro) +
                               " dps) differ from devices." +
                               std::string(device_name(setup.devices.front())) +
                               "; a raw log has one range pair: configure all devices alike");
    }
    setup.accel_range_g = accel;
    setup.gyro_range_dps = gyro;
    try {
      if (d.source == ImuSource::kSerial) {
        imu::SerialReaderConfig s;
        s.port = d.serial_port;
        s.baud = static_cast<std::uint32_t>(d.serial_baud_rate_bps);
        manager.add_serial(id, s);
      } else {
        imu::I2cDeviceConfig s;
        s.bus = d.i2c_bus;
        s.chip1_address = static_cast<int>(d.i2c_chip1_address);
        s.chip2_address = d.chips == 2 ? static_cast<int>(d.i2c_chip2_address) : -1;
        s.chip.accel_range_g = accel;
        s.chip.gyro_range_dps = gyro;
        manager.add_i2c(id, s);
      }
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(file + ": " + e.what());
    }
    setup.devices.push_back(id);
  }
  if (setup.devices.empty()) {
    throw std::runtime_error(file +
                             ": no device has source serial or i2c (devices.<name>.source)"
                             "; this command reads real yIMUs only");
  }
  return setup;
}

}  // namespace hesa::app

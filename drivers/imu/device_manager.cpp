#include "drivers/imu/device_manager.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "drivers/imu/serial_port.hpp"

namespace hesa::imu {

DeviceManager::DeviceManager() {
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    slots_[i].channel = std::make_unique<DeviceChannel>();
    slots_[i].channel->device = static_cast<DeviceId>(i);
  }
}

DeviceManager::~DeviceManager() { stop(); }

DeviceManager::Slot& DeviceManager::fresh_slot(DeviceId device) {
  if (running_) throw std::logic_error("DeviceManager: add devices before start()");
  Slot& s = slots_[index(device)];
  if (s.kind != Kind::kNone) {
    throw std::invalid_argument("devices." + std::string(device_name(device)) +
                                ": the device is configured twice");
  }
  return s;
}

void DeviceManager::add_serial(DeviceId device, const SerialReaderConfig& config) {
  const std::string where = "devices." + std::string(device_name(device));
  if (config.port.empty()) throw std::invalid_argument(where + ".serial_port: empty path");
  if (!baud_supported(config.baud)) {
    throw std::invalid_argument(where + ".serial_baud_rate_bps = " + std::to_string(config.baud) +
                                ": not a standard Linux rate (e.g. 115200, 460800, 921600, "
                                "1000000)");
  }
  Slot& s = fresh_slot(device);
  s.kind = Kind::kSerial;
  s.serial = std::make_unique<SerialReader>(config, *s.channel);
  s.description = "serial " + config.port + " at " + std::to_string(config.baud) + " baud";
}

void DeviceManager::add_i2c(DeviceId device, const I2cDeviceConfig& config) {
  const std::string where = "devices." + std::string(device_name(device));
  if (const std::string bad = validate(config); !bad.empty()) {
    throw std::invalid_argument(where + ": " + bad);
  }
  Slot& s = fresh_slot(device);
  s.kind = Kind::kI2c;
  s.i2c = std::make_unique<I2cReader>(config, *s.channel);
  char addr[32];
  if (config.chip2_address >= 0) {
    std::snprintf(addr, sizeof addr, "0x%02X+0x%02X", static_cast<unsigned>(config.chip1_address),
                  static_cast<unsigned>(config.chip2_address));
  } else {
    std::snprintf(addr, sizeof addr, "0x%02X", static_cast<unsigned>(config.chip1_address));
  }
  s.description = "i2c " + config.bus + " " + addr;
}

std::size_t DeviceManager::count() const noexcept {
  std::size_t n = 0;
  for (const auto& s : slots_) n += s.kind != Kind::kNone ? 1 : 0;
  return n;
}

void DeviceManager::start() {
  if (running_) return;
  running_ = true;
  for (auto& s : slots_) {
    if (s.serial) s.serial->start();
    if (s.i2c) s.i2c->start();
  }
}

void DeviceManager::stop() noexcept {
  for (auto& s : slots_) {
    if (s.serial) s.serial->stop();
    if (s.i2c) s.i2c->stop();
  }
  running_ = false;
}

std::string DeviceManager::describe(DeviceId device) const {
  const Slot& s = slots_[index(device)];
  return s.kind == Kind::kNone ? "none" : s.description;
}

std::string DeviceManager::last_error(DeviceId device) const {
  const Slot& s = slots_[index(device)];
  if (s.i2c) return s.i2c->last_error();
  const int e = s.channel->health.last_errno.load(std::memory_order_relaxed);
  if (s.serial && e != 0 && !s.channel->health.connected.load(std::memory_order_relaxed)) {
    return s.serial->config().port + ": " + std::strerror(e);
  }
  return "";
}

}  // namespace hesa::imu

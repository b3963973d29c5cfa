// I2cBus over Linux i2c-dev (/dev/i2c-N). Burst reads use one I2C_RDWR transaction (register
// write, repeated start, read) when the adapter does plain I²C, else an SMBus I²C-block read
// (what i2c-stub and SMBus-only adapters offer); both give one 14-byte burst, so the chip's
// output registers are read as one consistent sample.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/imu/i2c_bus.hpp"

namespace hesa::imu {

class LinuxI2cBus final : public I2cBus {
 public:
  LinuxI2cBus() = default;
  ~LinuxI2cBus() override;
  LinuxI2cBus(const LinuxI2cBus&) = delete;
  LinuxI2cBus& operator=(const LinuxI2cBus&) = delete;

  /// Opens the adapter and reads its functionality. 0 or errno (ENOTSUP: the adapter can
  /// neither I2C_RDWR nor SMBus byte data + I²C block read).
  int open(const std::string& path);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  bool plain_i2c() const noexcept { return plain_i2c_; }
  /// Forces the SMBus block path even on a plain-I²C adapter (tests).
  void force_smbus(bool on) noexcept { force_smbus_ = on; }

  int write_register(std::uint8_t address, std::uint8_t reg, std::uint8_t value) override;
  int read_register(std::uint8_t address, std::uint8_t reg, std::uint8_t& value) override;
  int read_registers(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> out) override;
  std::string name() const override { return path_; }

 private:
  int select(std::uint8_t address) noexcept;

  int fd_ = -1;
  std::string path_;
  int selected_ = -1;
  bool plain_i2c_ = false;
  bool force_smbus_ = false;
};

}  // namespace hesa::imu

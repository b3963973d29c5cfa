// The register-level I²C operations the MPU-6050 driver needs, as an interface so the driver
// runs against Linux i2c-dev (linux_i2c_bus.*) or a fake in unit tests. Every call returns 0
// or an errno value; none throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace hesa::imu {

class I2cBus {
 public:
  virtual ~I2cBus() = default;
  /// SMBus "write byte data": register `reg` of the chip at 7-bit `address` := value.
  virtual int write_register(std::uint8_t address, std::uint8_t reg, std::uint8_t value) = 0;
  /// SMBus "read byte data".
  virtual int read_register(std::uint8_t address, std::uint8_t reg, std::uint8_t& value) = 0;
  /// Reads out.size() (≤ 32) consecutive registers starting at `reg` in one transfer.
  virtual int read_registers(std::uint8_t address, std::uint8_t reg,
                             std::span<std::uint8_t> out) = 0;
  /// Where the bus is, for messages ("/dev/i2c-1").
  virtual std::string name() const = 0;
};

}  // namespace hesa::imu

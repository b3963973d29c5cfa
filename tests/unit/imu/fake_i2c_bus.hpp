// An in-memory I2cBus: 256 byte registers per address (like the kernel's i2c-stub), with
// injectable failures, for the MPU-6050 driver's unit tests.
#pragma once

#include <cerrno>
#include <map>
#include <vector>

#include "drivers/imu/i2c_bus.hpp"

namespace hesa::imu::testing {

class FakeI2cBus : public I2cBus {
 public:
  struct Chip {
    std::array<std::uint8_t, 256> regs{};
    std::vector<std::uint8_t> read_only;  ///< writes to these registers are ignored
  };
  std::map<std::uint8_t, Chip> chips;
  int fail_next = 0;  ///< the next N transfers fail with fail_errno
  int fail_errno = EREMOTEIO;
  bool fail_all = false;
  int transfers = 0;
  std::vector<std::pair<std::uint8_t, std::uint8_t>> writes;  ///< (reg, value) in order

  Chip& add_mpu6050(std::uint8_t address) {
    Chip& c = chips[address];
    c.regs[0x75] = 0x68;
    c.regs[0x6B] = 0x40;  // power-on: asleep
    return c;
  }

  int write_register(std::uint8_t address, std::uint8_t reg, std::uint8_t value) override {
    if (const int e = check(address); e != 0) return e;
    writes.emplace_back(reg, value);
    Chip& c = chips[address];
    for (auto ro : c.read_only) {
      if (ro == reg) return 0;
    }
    c.regs[reg] = value;
    return 0;
  }
  int read_register(std::uint8_t address, std::uint8_t reg, std::uint8_t& value) override {
    if (const int e = check(address); e != 0) return e;
    value = chips[address].regs[reg];
    return 0;
  }
  int read_registers(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> out) override {
    if (const int e = check(address); e != 0) return e;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = chips[address].regs[(reg + i) & 0xFF];
    return 0;
  }
  std::string name() const override { return "fake-i2c"; }

  /// Puts a 14-byte burst (ax, ay, az, temp, gx, gy, gz) into the data registers.
  void set_burst(std::uint8_t address, std::array<std::int16_t, 7> values) {
    for (std::size_t i = 0; i < 7; ++i) {
      const auto u = static_cast<std::uint16_t>(values[i]);
      chips[address].regs[0x3B + 2 * i] = static_cast<std::uint8_t>(u >> 8);
      chips[address].regs[0x3B + 2 * i + 1] = static_cast<std::uint8_t>(u & 0xFF);
    }
  }

 private:
  int check(std::uint8_t address) {
    ++transfers;
    if (fail_all) return fail_errno;
    if (fail_next > 0) {
      --fail_next;
      return fail_errno;
    }
    if (chips.find(address) == chips.end()) return ENXIO;  // no ACK
    return 0;
  }
};

}  // namespace hesa::imu::testing

#include "drivers/imu/linux_i2c_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hesa::imu {
namespace {

int smbus_access(int fd, std::uint8_t read_write, std::uint8_t command, std::uint32_t size,
                 i2c_smbus_data* data) noexcept {
  i2c_smbus_ioctl_data args{};
  args.read_write = read_write;
  args.command = command;
  args.size = size;
  args.data = data;
  if (::ioctl(fd, I2C_SMBUS, &args) < 0) return errno;
  return 0;
}

}  // namespace

LinuxI2cBus::~LinuxI2cBus() { close(); }

int LinuxI2cBus::open(const std::string& path) {
  close();
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return errno;
  unsigned long funcs = 0;
  if (::ioctl(fd, I2C_FUNCS, &funcs) < 0) {
    const int e = errno;
    ::close(fd);
    return e;
  }
  plain_i2c_ = (funcs & I2C_FUNC_I2C) != 0;
  const bool smbus = (funcs & I2C_FUNC_SMBUS_BYTE_DATA) == I2C_FUNC_SMBUS_BYTE_DATA &&
                     (funcs & I2C_FUNC_SMBUS_READ_I2C_BLOCK) != 0;
  if (!plain_i2c_ && !smbus) {
    ::close(fd);
    return ENOTSUP;
  }
  fd_ = fd;
  path_ = path;
  selected_ = -1;
  return 0;
}

void LinuxI2cBus::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  selected_ = -1;
}

int LinuxI2cBus::select(std::uint8_t address) noexcept {
  if (fd_ < 0) return EBADF;
  if (selected_ == address) return 0;
  if (::ioctl(fd_, I2C_SLAVE, static_cast<unsigned long>(address)) < 0) return errno;
  selected_ = address;
  return 0;
}

int LinuxI2cBus::write_register(std::uint8_t address, std::uint8_t reg, std::uint8_t value) {
  if (const int e = select(address); e != 0) return e;
  i2c_smbus_data data{};
  data.byte = value;
  return smbus_access(fd_, I2C_SMBUS_WRITE, reg, I2C_SMBUS_BYTE_DATA, &data);
}

int LinuxI2cBus::read_register(std::uint8_t address, std::uint8_t reg, std::uint8_t& value) {
  if (const int e = select(address); e != 0) return e;
  i2c_smbus_data data{};
  const int e = smbus_access(fd_, I2C_SMBUS_READ, reg, I2C_SMBUS_BYTE_DATA, &data);
  if (e == 0) value = data.byte;
  return e;
}

int LinuxI2cBus::read_registers(std::uint8_t address, std::uint8_t reg,
                                std::span<std::uint8_t> out) {
  if (out.empty() || out.size() > I2C_SMBUS_BLOCK_MAX) return EINVAL;
  if (fd_ < 0) return EBADF;
  if (plain_i2c_ && !force_smbus_) {
    std::uint8_t reg_byte = reg;
    i2c_msg msgs[2]{};
    msgs[0].addr = address;
    msgs[0].flags = 0;
    msgs[0].len = 1;
    msgs[0].buf = &reg_byte;
    msgs[1].addr = address;
    msgs[1].flags = I2C_M_RD;
    msgs[1].len = static_cast<__u16>(out.size());
    msgs[1].buf = out.data();
    i2c_rdwr_ioctl_data rdwr{msgs, 2};
    if (::ioctl(fd_, I2C_RDWR, &rdwr) < 0) return errno;
    return 0;
  }
  if (const int e = select(address); e != 0) return e;
  i2c_smbus_data data{};
  data.block[0] = static_cast<__u8>(out.size());
  const int e = smbus_access(fd_, I2C_SMBUS_READ, reg, I2C_SMBUS_I2C_BLOCK_DATA, &data);
  if (e != 0) return e;
  if (data.block[0] != out.size()) return EIO;  // short block
  std::memcpy(out.data(), &data.block[1], out.size());
  return 0;
}

}  // namespace hesa::imu

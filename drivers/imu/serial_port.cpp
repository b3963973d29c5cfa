#include "drivers/imu/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

namespace hesa::imu {
namespace {

struct BaudEntry {
  std::uint32_t baud;
  speed_t code;
};
constexpr BaudEntry kBauds[] = {
    {50, B50},           {75, B75},           {110, B110},         {134, B134},
    {150, B150},         {200, B200},         {300, B300},         {600, B600},
    {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

bool baud_code(std::uint32_t baud, speed_t& code) noexcept {
  for (const auto& e : kBauds) {
    if (e.baud == baud) {
      code = e.code;
      return true;
    }
  }
  return false;
}

}  // namespace

bool baud_supported(std::uint32_t baud) noexcept {
  speed_t code{};
  return baud_code(baud, code);
}

int make_raw(int fd, std::uint32_t baud) noexcept {
  speed_t code{};
  if (!baud_code(baud, code)) return EINVAL;
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return errno;
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, code) != 0 || ::cfsetospeed(&tio, code) != 0) return errno;
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) return errno;
  return 0;
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

int SerialPort::open(const std::string& path, std::uint32_t baud) {
  close();
  if (!baud_supported(baud)) return EINVAL;
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno;
  if (::isatty(fd) == 0) {
    const int e = errno;
    ::close(fd);
    return e == 0 ? ENOTTY : e;
  }
  if (::ioctl(fd, TIOCEXCL) != 0) {
    const int e = errno;
    ::close(fd);
    return e;
  }
  const int e = make_raw(fd, baud);
  if (e != 0) {
    ::close(fd);
    return e;
  }
  fd_ = fd;
  return 0;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

IoResult SerialPort::read(std::span<std::uint8_t> out, int timeout_ms) noexcept {
  IoResult r;
  if (fd_ < 0) {
    r.status = IoStatus::kError;
    r.error_number = EBADF;
    return r;
  }
  pollfd pfd{fd_, POLLIN, 0};
  const int n = ::poll(&pfd, 1, timeout_ms);
  if (n < 0) {
    if (errno == EINTR) {
      r.status = IoStatus::kTimeout;
      return r;
    }
    r.status = IoStatus::kError;
    r.error_number = errno;
    return r;
  }
  if (n == 0) {
    r.status = IoStatus::kTimeout;
    return r;
  }
  if ((pfd.revents & POLLNVAL) != 0) {
    r.status = IoStatus::kError;
    r.error_number = EBADF;
    return r;
  }
  // Bytes still buffered are delivered before the hang-up is reported.
  const ssize_t got = ::read(fd_, out.data(), out.size());
  if (got > 0) {
    r.bytes = static_cast<std::size_t>(got);
    return r;
  }
  if (got == 0) {  // readable but end of file: the other side is gone
    r.status = IoStatus::kHangup;
    return r;
  }
  const int e = errno;
  if (e == EAGAIN || e == EINTR) {
    if ((pfd.revents & (POLLHUP | POLLERR)) != 0) {
      r.status = IoStatus::kHangup;
    } else {
      r.status = IoStatus::kTimeout;
    }
    return r;
  }
  r.status = (e == EIO || e == ENXIO || e == ENODEV) ? IoStatus::kHangup : IoStatus::kError;
  r.error_number = e;
  return r;
}

IoResult SerialPort::write(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept {
  IoResult r;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int e = errno;
    if (n < 0 && (e == EAGAIN || e == EINTR)) {
      pollfd pfd{fd_, POLLOUT, 0};
      const int p = ::poll(&pfd, 1, timeout_ms);
      if (p == 0) {
        r.status = IoStatus::kTimeout;
        break;
      }
      if (p > 0 && (pfd.revents & (POLLHUP | POLLERR)) != 0 && (pfd.revents & POLLOUT) == 0) {
        r.status = IoStatus::kHangup;
        break;
      }
      continue;
    }
    r.status = (e == EIO || e == ENXIO || e == ENODEV) ? IoStatus::kHangup : IoStatus::kError;
    r.error_number = e;
    break;
  }
  r.bytes = done;
  return r;
}

}  // namespace hesa::imu

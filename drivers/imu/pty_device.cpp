#include "drivers/imu/pty_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hesa::imu {
namespace {
[[noreturn]] void fail(const std::string& what, int e) {
  throw std::runtime_error("pty: " + what + " failed: " + std::strerror(e));
}
}  // namespace

PtyDevice::~PtyDevice() { unplug(); }

void PtyDevice::plug(const std::string& link_path, std::uint32_t baud) {
  unplug();
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (m < 0) fail("posix_openpt", errno);
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0) {
    const int e = errno;
    ::close(m);
    fail("grantpt/unlockpt", e);
  }
  std::array<char, 128> name{};
  if (::ptsname_r(m, name.data(), name.size()) != 0) {
    const int e = errno;
    ::close(m);
    fail("ptsname_r", e);
  }
  const int s = ::open(name.data(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0) {
    const int e = errno;
    ::close(m);
    fail(std::string("open ") + name.data(), e);
  }
  const int e = make_raw(s, baud);
  if (e != 0) {
    ::close(s);
    ::close(m);
    fail("raw mode on " + std::string(name.data()), e);
  }
  master_ = m;
  slave_keepalive_ = s;
  slave_path_ = name.data();
  if (!link_path.empty()) {
    const std::string tmp = link_path + ".tmp";
    ::unlink(tmp.c_str());
    if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 ||
        ::rename(tmp.c_str(), link_path.c_str()) != 0) {
      const int le = errno;
      unplug();
      fail("symlink " + link_path + " -> " + slave_path_, le);
    }
    link_path_ = link_path;
  }
}

void PtyDevice::unplug() noexcept {
  if (!link_path_.empty()) {
    ::unlink(link_path_.c_str());
    link_path_.clear();
  }
  if (master_ >= 0) {
    ::close(master_);
    master_ = -1;
  }
  if (slave_keepalive_ >= 0) {
    ::close(slave_keepalive_);
    slave_keepalive_ = -1;
  }
}

IoResult PtyDevice::write(std::span<const std::uint8_t> bytes) noexcept {
  IoResult r;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    r.status = IoStatus::kError;
    r.error_number = errno;
    break;
  }
  r.bytes = done;
  return r;
}

}  // namespace hesa::imu

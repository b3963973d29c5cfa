// The device side of a pseudo-terminal pair, for tests, benchmarks and `hesa imu emulate`:
// it owns the master, keeps the slave configured raw, and publishes the slave under a stable
// path (a symlink, as udev's /dev/serial/by-id does), so a reader can reopen the same path
// after an "unplug" (closing the master hangs the slave up) and a "replug" (a new pair).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "drivers/imu/serial_port.hpp"

namespace hesa::imu {

class PtyDevice {
 public:
  PtyDevice() = default;
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  /// Creates a pty pair, sets the slave raw at `baud`, and points `link_path` (if not empty)
  /// at the slave. Throws std::runtime_error naming the failing call.
  void plug(const std::string& link_path, std::uint32_t baud = 921600);
  /// Closes the master (the reader sees a hang-up) and removes the link.
  void unplug() noexcept;
  bool plugged() const noexcept { return master_ >= 0; }

  /// Writes all bytes to the master (blocking until the pty takes them).
  IoResult write(std::span<const std::uint8_t> bytes) noexcept;

  const std::string& slave_path() const noexcept { return slave_path_; }
  int master_fd() const noexcept { return master_; }

 private:
  int master_ = -1;
  int slave_keepalive_ = -1;  ///< keeps the slave's raw settings while no reader has it open
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace hesa::imu

// A serial port in raw 8N1 mode (termios), for USB-serial adapters, on-board UARTs,
// Bluetooth SPP (/dev/rfcommN) and pseudo-terminals alike. It only moves bytes and returns
// error codes; decoding is elsewhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace hesa::imu {

enum class IoStatus : std::uint8_t {
  kOk,       ///< bytes > 0
  kTimeout,  ///< nothing arrived within the timeout
  kHangup,   ///< the device went away (unplug, master closed, Bluetooth link lost)
  kError,    ///< another error; `error_number` says which
};

struct IoResult {
  IoStatus status = IoStatus::kOk;
  std::size_t bytes = 0;
  int error_number = 0;
};

/// Whether `baud` is one of the standard Linux rates this port can set (50 … 4 000 000,
/// including 921600 and 1000000).
bool baud_supported(std::uint32_t baud) noexcept;

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  /// Opens `path` non-blocking without becoming its controlling terminal, takes exclusive
  /// access (TIOCEXCL), and sets raw 8N1 at `baud`, no flow control, no echo, no line
  /// editing. Returns 0 or an errno value (EINVAL for an unsupported baud).
  int open(const std::string& path, std::uint32_t baud);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }

  /// Waits up to `timeout_ms` for bytes and reads what is there (never more than out.size()).
  IoResult read(std::span<std::uint8_t> out, int timeout_ms) noexcept;
  /// Writes all bytes, waiting up to `timeout_ms` in total for room.
  IoResult write(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept;

 private:
  int fd_ = -1;
};

/// Puts an already open terminal file descriptor into raw 8N1 at `baud`. 0 or errno.
int make_raw(int fd, std::uint32_t baud) noexcept;

}  // namespace hesa::imu

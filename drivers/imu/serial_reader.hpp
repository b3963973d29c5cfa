// One serial yIMU device: a reader thread that opens the port, decodes frames, stamps them
// on the host clock and pushes DeviceSamples into the device's SPSC queue. When the port
// hangs up (USB unplug, Bluetooth link lost, pty master closed) it closes it, counts the
// disconnect, and keeps trying to open the same path until it reappears; the controller
// never stops (the stream goes stale and the supervisor reacts, S12).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "drivers/imu/device_clock.hpp"
#include "drivers/imu/device_health.hpp"
#include "drivers/imu/yimu_decoder.hpp"

namespace hesa::imu {

struct SerialReaderConfig {
  std::string port;  ///< /dev/ttyUSB0, /dev/ttyAMA0, /dev/rfcomm0, a pty ...
  std::uint32_t baud = 921600;
  int expected_device_id = -1;  ///< frames from another id are dropped; -1 accepts any
  int poll_timeout_ms = 5;      ///< how long one read waits (bounds the stop latency)
  /// How long a read waits while the decoder holds a complete frame for its look-ahead byte
  /// (1 in 256 frames end in 0xA5, docs/yimu-protocol.md): in a running stream the next
  /// frame's first byte decides it within one frame period; if the stream has paused, the
  /// frame is released after this long.
  int hold_timeout_ms = 2;
  int reconnect_interval_ms = 10;  ///< between attempts to reopen a vanished port
  /// Discard bytes the kernel buffered before the port was opened (stale samples).
  bool flush_on_open = true;
};

class SerialReader {
 public:
  SerialReader(SerialReaderConfig config, DeviceChannel& channel);
  ~SerialReader();
  SerialReader(const SerialReader&) = delete;
  SerialReader& operator=(const SerialReader&) = delete;

  void start();
  void stop() noexcept;  ///< joins the thread

  const SerialReaderConfig& config() const noexcept { return config_; }

 private:
  void run() noexcept;
  void publish_decoder_stats() noexcept;
  void deliver(const YimuFrame& frame, std::int64_t now_ns) noexcept;

  SerialReaderConfig config_;
  DeviceChannel& channel_;
  YimuDecoder decoder_;
  DeviceClock clock_;  ///< reader thread only
  RateMeter rate_;     ///< reader thread only
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hesa::imu

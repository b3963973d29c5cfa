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

#include "drivers/imu/device_health.hpp"
#include "drivers/imu/yimu_decoder.hpp"

namespace hesa::imu {

struct SerialReaderConfig {
  std::string port;  ///< /dev/ttyUSB0, /dev/ttyAMA0, /dev/rfcomm0, a pty ...
  std::uint32_t baud = 921600;
  int expected_device_id = -1;     ///< frames from another id are dropped; -1 accepts any
  int poll_timeout_ms = 5;         ///< how long one read waits (bounds the stop latency)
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

  SerialReaderConfig config_;
  DeviceChannel& channel_;
  YimuDecoder decoder_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hesa::imu

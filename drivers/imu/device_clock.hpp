// Maps a device's 32-bit microsecond clock onto the host monotonic clock (pure, rt-safe).
//
// Serial and Bluetooth links deliver bytes in bursts (USB polling, RFCOMM packets), so the
// host receive time of a frame is late by a varying amount; the device timestamp is not. The
// mapping keeps offset = min over frames of (host_rx_ns - device_ns), i.e. the least-delayed
// frame, and lets the offset creep up by `drift_ppm` of the elapsed device time so it follows a
// device crystal that runs slow. Stamps never go backward (S19): each is at least the previous
// one + 1 ns. A backward device clock (device restart) restarts the mapping.
#pragma once

#include <cstdint>

namespace hesa::imu {

class DeviceClock {
 public:
  explicit DeviceClock(double drift_ppm = 200.0) noexcept : drift_ppm_(drift_ppm) {}

  /// rt-safe.
  std::int64_t to_host_ns(std::uint32_t device_time_us, std::int64_t host_rx_ns) noexcept {
    if (!started_) {
      started_ = true;
      device_us_ = device_time_us;
      device_ns_ = 0;
      offset_ns_ = host_rx_ns;
      last_stamp_ns_ = host_rx_ns;
      return host_rx_ns;
    }
    const auto step_us = static_cast<std::uint32_t>(device_time_us - device_us_);
    if (step_us >= 0x80000000u) {  // backward: the device restarted its clock
      ++restarts_;
      started_ = false;
      const std::int64_t floor = last_stamp_ns_ + 1;
      const std::int64_t s = to_host_ns(device_time_us, host_rx_ns);
      last_stamp_ns_ = s < floor ? floor : s;
      return last_stamp_ns_;
    }
    device_us_ = device_time_us;
    const std::int64_t step_ns = static_cast<std::int64_t>(step_us) * 1000;
    device_ns_ += step_ns;
    offset_ns_ += static_cast<std::int64_t>(static_cast<double>(step_ns) * drift_ppm_ * 1e-6);
    const std::int64_t candidate = host_rx_ns - device_ns_;
    if (candidate < offset_ns_) offset_ns_ = candidate;
    std::int64_t stamp = device_ns_ + offset_ns_;
    if (stamp <= last_stamp_ns_) stamp = last_stamp_ns_ + 1;
    last_stamp_ns_ = stamp;
    return stamp;
  }

  void reset() noexcept { started_ = false; }
  std::uint64_t restarts() const noexcept { return restarts_; }

 private:
  double drift_ppm_;
  bool started_ = false;
  std::uint32_t device_us_ = 0;
  std::int64_t device_ns_ = 0;  ///< unwrapped device time since the first frame
  std::int64_t offset_ns_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace hesa::imu

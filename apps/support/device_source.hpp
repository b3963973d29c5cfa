// The yIMU reader threads (imu::DeviceManager) as the loop driver's sample source on the
// device: each tick drains every device's queue up to the tick's time. A sample whose device
// stamp maps to just after the tick (the reader stamped it between the wake-up and the drain)
// waits for the next tick, so a tick never sees a sample from its own future. rt-safe.
#pragma once

#include <array>

#include "controller/runtime/loop_driver.hpp"
#include "drivers/imu/device_manager.hpp"

namespace hesa {

class DeviceReaderSource final : public runtime::SampleSource {
 public:
  DeviceReaderSource(imu::DeviceManager& devices,
                     const std::array<bool, kDeviceCount>& present) noexcept
      : devices_(devices), present_(present) {}

  void read(TickInput& in) noexcept override {
    for (std::size_t i = 0; i < kDeviceCount; ++i) {
      if (!present_[i]) continue;
      DeviceBatch& b = in.devices[i];
      for (;;) {
        if (!held_[i] && !devices_.pop(static_cast<DeviceId>(i), next_[i])) break;
        held_[i] = next_[i].stamp_ns > in.stamp_ns;
        if (held_[i]) break;
        if (b.count < kMaxSamplesPerTick) {
          b.samples[b.count++] = next_[i];
        } else {
          ++b.dropped;
        }
      }
    }
  }

 private:
  imu::DeviceManager& devices_;
  std::array<bool, kDeviceCount> present_;
  std::array<DeviceSample, kDeviceCount> next_{};
  std::array<bool, kDeviceCount> held_{};
};

}  // namespace hesa

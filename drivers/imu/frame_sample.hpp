// yIMU frame / MPU-6050 burst -> hesa::DeviceSample in SampleUnits::kRaw (formats.md §1).
// Pure, rt-safe.
#pragma once

#include <cstdint>

#include "common/imu_sample.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {

/// Raw register values held exactly in doubles; chip 2 as it reports, in its own axes.
inline ChipReading to_chip_reading(const ChipRaw& raw) noexcept {  // rt-safe
  ChipReading r;
  for (std::size_t i = 0; i < 3; ++i) {
    r.accel[i] = raw.accel[i];
    r.gyro[i] = raw.gyro[i];
  }
  r.temperature = raw.temperature;
  return r;
}

inline DeviceSample to_device_sample(const YimuFrame& frame, DeviceId device,
                                     std::int64_t stamp_ns) noexcept {  // rt-safe
  DeviceSample s;
  s.stamp_ns = stamp_ns;
  s.seq = frame.seq;
  s.device = device;
  s.has_chip2 = frame.has_chip2();
  s.chip1 = to_chip_reading(frame.chip1);
  if (s.has_chip2) s.chip2 = to_chip_reading(frame.chip2);
  return s;
}

}  // namespace hesa::imu

// One yIMU device sample as it comes off the wire or out of a raw log.
#pragma once

#include <array>
#include <cstdint>

#include "common/body.hpp"

namespace hesa {

/// How the numbers of a ChipReading are expressed (formats.md §1 `units`).
enum class SampleUnits : std::uint8_t {
  kRaw,  ///< MPU6050 register values (int16 held exactly in a double)
  kSi,   ///< m/s², rad/s, °C
};

/// One chip's reading, in the chip's own axes.
struct ChipReading {
  std::array<double, 3> accel{};  ///< raw LSB or m/s² (specific force)
  std::array<double, 3> gyro{};   ///< raw LSB or rad/s
  double temperature = 0.0;       ///< raw TEMP_OUT or °C
};

/// One device sample: chip 1 (reference) and, for a dual-chip yIMU, chip 2 in its own axes.
struct DeviceSample {
  std::int64_t stamp_ns = 0;  ///< host monotonic clock when the sample was taken
  std::uint16_t seq = 0;      ///< per-device counter, wraps 65535 → 0
  DeviceId device = DeviceId::kTorso;
  bool has_chip2 = false;
  ChipReading chip1;
  ChipReading chip2;
};

}  // namespace hesa

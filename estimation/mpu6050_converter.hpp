// MPU-6050 register values → SI units (REFERENCE.md §2, formats.md §1), with per-channel
// saturation detection. Stateless: a Config and a pure convert().
#pragma once

#include <cmath>

#include "common/imu_sample.hpp"
#include "common/schema.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

struct Mpu6050ConverterConfig {
  /// Accelerometer full-scale range, g (AFS_SEL: 2, 4, 8 or 16). ±4 g suits walking impacts.
  double accel_range_g = 4.0;
  /// Gyroscope full-scale range, °/s (FS_SEL: 250, 500, 1000 or 2000). A thigh turns faster
  /// than 250 °/s in brisk walking, so ±500 °/s is the default.
  double gyro_range_dps = 500.0;
};

/// The `conversion` keys (section of a device's estimation config).
void describe(schema::Section& section, Mpu6050ConverterConfig& config);

/// Throws std::invalid_argument naming the key when a range is not one the chip supports.
void validate(const Mpu6050ConverterConfig& config);

struct ConvertedChip {
  ImuSi si;                        ///< chip's own axes
  SaturationMask saturated = 0;    ///< channels at or beyond full scale (raw units only)
  bool finite = true;              ///< every accel and gyro value was finite
  bool temperature_valid = true;   ///< the temperature was finite (si logs may leave it empty)
};

/// ConvertedChip with the six motion channels as one array (the per-device pipeline's form).
struct ConvertedChannels {
  ImuChannels si;                  ///< chip's own axes
  double temperature_c = 0.0;
  SaturationMask saturated = 0;
  bool finite = true;
  bool temperature_valid = true;
};

class Mpu6050Converter {
 public:
  /// Validates the config (throws std::invalid_argument); computes the scale factors.
  explicit Mpu6050Converter(const Mpu6050ConverterConfig& config);

  /// rt-safe. kRaw: LSB → SI with scale 32768/range (formats.md §1), T = raw/340 + 36.53 °C,
  /// saturation where a raw value is ≥ 32767 or ≤ −32768. kSi: passthrough, saturation unknown
  /// (reported as not saturated).
  ConvertedChip convert(const ChipReading& reading, SampleUnits units) const noexcept;
  /// rt-safe. The same conversion with the channels as one array; inline: it runs for both
  /// chips of every device sample on the control thread.
  ConvertedChannels convert_channels(const ChipReading& reading, SampleUnits units) const noexcept;

  double accel_m_s2_per_lsb() const noexcept { return accel_scale_; }
  double gyro_rad_s_per_lsb() const noexcept { return gyro_scale_; }
  /// Largest representable magnitude, SI (the positive full scale).
  double accel_full_scale_m_s2() const noexcept { return accel_scale_ * 32767.0; }
  double gyro_full_scale_rad_s() const noexcept { return gyro_scale_ * 32767.0; }

  static constexpr double kRawMax = 32767.0;
  static constexpr double kRawMin = -32768.0;

 private:
  double accel_scale_ = 0.0;
  double gyro_scale_ = 0.0;
  ImuChannels scale_ = ImuChannels::Zero();  ///< accel_scale_ ×3, gyro_scale_ ×3
};

// rt-safe
inline ConvertedChannels Mpu6050Converter::convert_channels(const ChipReading& r,
                                                            SampleUnits units) const noexcept {
  ConvertedChannels out;
  ImuChannels x;
  x << r.accel[0], r.accel[1], r.accel[2], r.gyro[0], r.gyro[1], r.gyro[2];
  out.finite = all_finite(x);
  out.temperature_valid = std::isfinite(r.temperature);
  if (units == SampleUnits::kSi) {
    out.si = x;
    out.temperature_c = r.temperature;
    return out;
  }
  out.si = x * scale_;
  out.temperature_c = r.temperature * (1.0 / 340.0) + 36.53;  // (see mpu6050::temperature_c)
  // Every |x| below 32767 (the common case) means no channel is at full scale; otherwise they
  // are tested one by one. (A NaN is not at full scale; maxCoeff may then return it, and the
  // test below fails, so the loop decides.)
  if (!(x.abs().maxCoeff() < kRawMax)) {
    unsigned sat = 0;
    for (int i = 0; i < 6; ++i) {
      if (x[i] >= kRawMax || x[i] <= kRawMin) sat |= 1u << i;
    }
    out.saturated = static_cast<SaturationMask>(sat);
  }
  return out;
}

// rt-safe
inline ConvertedChip Mpu6050Converter::convert(const ChipReading& r,
                                               SampleUnits units) const noexcept {
  const ConvertedChannels c = convert_channels(r, units);
  ConvertedChip out;
  out.si = to_imu_si(c.si, c.temperature_c);
  out.saturated = c.saturated;
  out.finite = c.finite;
  out.temperature_valid = c.temperature_valid;
  return out;
}

}  // namespace hesa::estimation

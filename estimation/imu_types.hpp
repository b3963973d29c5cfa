// Plain SI values that flow between the estimation stages of one device.
#pragma once

#include <cstdint>

#include "common/math_types.hpp"

namespace hesa::estimation {

/// One chip's (or one fused device's) reading in SI units, in the named frame of its owner.
struct ImuSi {
  Vec3 accel_m_s2 = Vec3::Zero();  ///< specific force: +9.81 along the up axis at rest
  Vec3 gyro_rad_s = Vec3::Zero();
  double temperature_c = 0.0;
};

/// Saturation bits of one chip: bit i = accel axis i, bit 3 + i = gyro axis i.
using SaturationMask = std::uint8_t;
inline constexpr SaturationMask kAccelSaturationBits = 0x07;
inline constexpr SaturationMask kGyroSaturationBits = 0x38;

/// true when every component of v is finite.
inline bool all_finite(const Vec3& v) noexcept { return v.allFinite(); }

}  // namespace hesa::estimation

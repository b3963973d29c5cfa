// MPU-6050 register map (rev 4.2; REFERENCE.md §2) and the range/scale tables. Pure.
#pragma once

#include <cstdint>
#include <optional>

namespace hesa::imu::mpu6050 {

inline constexpr std::uint8_t kSmplrtDiv = 0x19;
inline constexpr std::uint8_t kConfig = 0x1A;
inline constexpr std::uint8_t kGyroConfig = 0x1B;
inline constexpr std::uint8_t kAccelConfig = 0x1C;
inline constexpr std::uint8_t kAccelXoutH = 0x3B;  ///< start of the 14-byte burst
inline constexpr std::uint8_t kPwrMgmt1 = 0x6B;
inline constexpr std::uint8_t kWhoAmI = 0x75;
inline constexpr std::uint8_t kWhoAmIValue = 0x68;
inline constexpr std::uint8_t kAddressAd0Low = 0x68;
inline constexpr std::uint8_t kAddressAd0High = 0x69;
inline constexpr std::uint8_t kPwrSleepBit = 0x40;

/// AFS_SEL for ±2/4/8/16 g; nullopt for any other range.
constexpr std::optional<std::uint8_t> accel_fs_sel(int range_g) noexcept {
  switch (range_g) {
    case 2:
      return 0;
    case 4:
      return 1;
    case 8:
      return 2;
    case 16:
      return 3;
    default:
      return std::nullopt;
  }
}
/// FS_SEL for ±250/500/1000/2000 °/s.
constexpr std::optional<std::uint8_t> gyro_fs_sel(int range_dps) noexcept {
  switch (range_dps) {
    case 250:
      return 0;
    case 500:
      return 1;
    case 1000:
      return 2;
    case 2000:
      return 3;
    default:
      return std::nullopt;
  }
}
/// formats.md §1: LSB per g = 32768 / range_g (16384, 8192, 4096, 2048).
constexpr double accel_lsb_per_g(int range_g) noexcept { return 32768.0 / range_g; }
/// LSB per °/s = 32768 / range_dps (131.07, 65.5, 32.8, 16.4 in the datasheet's rounding).
constexpr double gyro_lsb_per_dps(int range_dps) noexcept { return 32768.0 / range_dps; }
/// raw / 340 + 36.53 (datasheet), the division as a multiply by the reciprocal (a division is
/// ~13 cycles on the control path; the two differ by at most one rounding).
constexpr double temperature_c(double raw) noexcept { return raw * (1.0 / 340.0) + 36.53; }

/// Gyro output rate / (1 + SMPLRT_DIV): 8 kHz with DLPF_CFG 0 or 7, else 1 kHz.
constexpr double sample_rate_hz(int dlpf_cfg, int divider) noexcept {
  const double base = (dlpf_cfg == 0 || dlpf_cfg == 7) ? 8000.0 : 1000.0;
  return base / (1.0 + divider);
}

}  // namespace hesa::imu::mpu6050

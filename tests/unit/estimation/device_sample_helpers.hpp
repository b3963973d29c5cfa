// Helpers to build raw dual-chip DeviceSamples for the device-pipeline tests.
#pragma once

#include <cmath>
#include <random>

#include "common/imu_sample.hpp"
#include "common/math_types.hpp"
#include "common/units.hpp"

namespace hesa::estimation::testing {

/// A raw dual-chip sample of a device with specific force `f` and rate `w` in the device axes;
/// chip 2 rotated 180° about x; per-chip gyro bias (rad/s, own axes) and noise; ±4 g, ±500 °/s.
inline DeviceSample raw_dual_sample(std::int64_t stamp_ns, const Vec3& f, const Vec3& w,
                                    const Vec3& bias1, const Vec3& bias2, std::mt19937& rng,
                                    double noise_lsb = 2.0) {
  std::normal_distribution<double> n(0.0, noise_lsb);
  const double a_lsb = 32768.0 / (4.0 * kStandardGravity_m_s2);
  const double g_lsb = 32768.0 / (500.0 * kRadPerDeg);
  const Mat3 m = Vec3(1.0, -1.0, -1.0).asDiagonal();  // chip 2 → chip 1 (its own inverse)
  const Vec3 f2 = m * f;
  const Vec3 w2 = m * w;
  DeviceSample s;
  s.stamp_ns = stamp_ns;
  s.has_chip2 = true;
  auto q = [](double v) { return std::clamp(std::round(v), -32768.0, 32767.0); };
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.chip1.accel[k] = q(f[i] * a_lsb + n(rng));
    s.chip1.gyro[k] = q((w[i] + bias1[i]) * g_lsb + n(rng));
    s.chip2.accel[k] = q(f2[i] * a_lsb + n(rng));
    s.chip2.gyro[k] = q((w2[i] + bias2[i]) * g_lsb + n(rng));
  }
  s.chip1.temperature = (30.0 - 36.53) * 340.0;
  s.chip2.temperature = (31.0 - 36.53) * 340.0;
  return s;
}

}  // namespace hesa::estimation::testing

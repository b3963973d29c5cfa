#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"
#include "estimation/mpu6050_converter.hpp"

namespace hesa::estimation {
namespace {

TEST(Mpu6050Converter, DefaultRangesScaleRawToSi) {
  const Mpu6050Converter c{Mpu6050ConverterConfig{}};
  ChipReading r;
  r.accel = {8192.0, -8192.0, 0.0};  // ±4 g: 8192 LSB/g
  r.gyro = {65.536, -655.36, 0.0};   // ±500 °/s: 65.536 LSB/(°/s)
  r.temperature = 340.0;             // 1 + 36.53 °C
  const auto out = c.convert(r, SampleUnits::kRaw);
  EXPECT_NEAR(out.si.accel_m_s2.x(), kStandardGravity_m_s2, 1e-12);
  EXPECT_NEAR(out.si.accel_m_s2.y(), -kStandardGravity_m_s2, 1e-12);
  EXPECT_NEAR(out.si.gyro_rad_s.x(), deg_to_rad(1.0), 1e-12);
  EXPECT_NEAR(out.si.gyro_rad_s.y(), deg_to_rad(-10.0), 1e-12);
  EXPECT_NEAR(out.si.temperature_c, 37.53, 1e-12);
  EXPECT_EQ(out.saturated, 0);
  EXPECT_TRUE(out.finite);
}

TEST(Mpu6050Converter, EveryRangeOfTheDatasheet) {
  for (double g : {2.0, 4.0, 8.0, 16.0}) {
    for (double dps : {250.0, 500.0, 1000.0, 2000.0}) {
      const Mpu6050Converter c{{g, dps}};
      EXPECT_NEAR(c.accel_m_s2_per_lsb() * 32768.0, g * kStandardGravity_m_s2, 1e-9);
      EXPECT_NEAR(c.gyro_rad_s_per_lsb() * 32768.0, deg_to_rad(dps), 1e-12);
    }
  }
}

TEST(Mpu6050Converter, RejectsUnsupportedRanges) {
  EXPECT_THROW(Mpu6050Converter({3.0, 500.0}), std::invalid_argument);
  EXPECT_THROW(Mpu6050Converter({4.0, 300.0}), std::invalid_argument);
}

TEST(Mpu6050Converter, SaturationPerChannelAtBothEnds) {
  const Mpu6050Converter c{Mpu6050ConverterConfig{}};
  ChipReading r;
  r.accel = {32767.0, 100.0, -32768.0};
  r.gyro = {0.0, -32768.0, 32766.0};
  const auto out = c.convert(r, SampleUnits::kRaw);
  EXPECT_EQ(out.saturated, (1u << 0) | (1u << 2) | (1u << 4));
}

TEST(Mpu6050Converter, SiPassesThroughWithSaturationUnknown) {
  const Mpu6050Converter c{Mpu6050ConverterConfig{}};
  ChipReading r;
  r.accel = {1.0, 2.0, 1e6};
  r.gyro = {0.1, 0.2, 0.3};
  r.temperature = 25.0;
  const auto out = c.convert(r, SampleUnits::kSi);
  EXPECT_EQ(out.si.accel_m_s2, Vec3(1.0, 2.0, 1e6));
  EXPECT_EQ(out.si.gyro_rad_s, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(out.si.temperature_c, 25.0);
  EXPECT_EQ(out.saturated, 0);
}

TEST(Mpu6050Converter, NonFiniteIsReportedMissingTemperatureSeparately) {
  const Mpu6050Converter c{Mpu6050ConverterConfig{}};
  ChipReading r;
  r.temperature = std::numeric_limits<double>::quiet_NaN();
  auto out = c.convert(r, SampleUnits::kSi);
  EXPECT_TRUE(out.finite);
  EXPECT_FALSE(out.temperature_valid);
  r.gyro[1] = std::numeric_limits<double>::infinity();
  out = c.convert(r, SampleUnits::kRaw);
  EXPECT_FALSE(out.finite);
}

}  // namespace
}  // namespace hesa::estimation

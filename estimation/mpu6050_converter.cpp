#include "estimation/mpu6050_converter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/units.hpp"

namespace hesa::estimation {

void describe(schema::Section& s, Mpu6050ConverterConfig& c) {
  s.real("accel_range_g", c.accel_range_g, 2.0, 16.0,
         "MPU-6050 accelerometer full-scale range (2, 4, 8 or 16 g)", 4.0);
  s.real("gyro_range_dps", c.gyro_range_dps, 250.0, 2000.0,
         "MPU-6050 gyroscope full-scale range (250, 500, 1000 or 2000 deg/s)", 500.0);
}

void validate(const Mpu6050ConverterConfig& c) {
  const auto one_of = [](double v, std::initializer_list<double> allowed) {
    for (double a : allowed) {
      if (v == a) return true;
    }
    return false;
  };
  if (!one_of(c.accel_range_g, {2.0, 4.0, 8.0, 16.0})) {
    throw std::invalid_argument("conversion.accel_range_g = " + std::to_string(c.accel_range_g) +
                                ": the MPU-6050 supports 2, 4, 8 or 16 g; set one of them");
  }
  if (!one_of(c.gyro_range_dps, {250.0, 500.0, 1000.0, 2000.0})) {
    throw std::invalid_argument("conversion.gyro_range_dps = " +
                                std::to_string(c.gyro_range_dps) +
                                ": the MPU-6050 supports 250, 500, 1000 or 2000 deg/s");
  }
}

Mpu6050Converter::Mpu6050Converter(const Mpu6050ConverterConfig& config) {
  validate(config);
  accel_scale_ = config.accel_range_g * kStandardGravity_m_s2 / 32768.0;
  gyro_scale_ = config.gyro_range_dps * kRadPerDeg / 32768.0;
  scale_ << accel_scale_, accel_scale_, accel_scale_, gyro_scale_, gyro_scale_, gyro_scale_;
}

}  // namespace hesa::estimation

#include "estimation/rest_detector.hpp"

#include <cmath>
#include <stdexcept>

namespace hesa::estimation {

void describe(schema::Section& s, RestDetectorConfig& c) {
  s.real("gyro_threshold_rad_s", c.gyro_threshold_rad_s, 0.001, 2.0,
         "gyro norm above this is motion", 0.10);
  s.real("accel_deviation_m_s2", c.accel_deviation_m_s2, 0.01, 10.0,
         "specific force farther than this from its running mean is motion", 1.0);
  s.real("gravity_tolerance_m_s2", c.gravity_tolerance_m_s2, 0.01, 10.0,
         "specific force norm farther than this from gravity is motion", 1.0);
  s.real("window_s", c.window_s, 0.05, 30.0, "every sample of this window must be still", 1.0);
  s.real("gravity_m_s2", c.gravity_m_s2, 9.7, 9.9, "local gravity", 9.80665);
}

RestDetector::RestDetector(const RestDetectorConfig& config) : config_(config) {
  if (!(config.window_s > 0.0)) throw std::invalid_argument("rest.window_s must be > 0");
  mean_time_constant_s_ = 0.25 * config.window_s;
  gyro_threshold_sq_ = config.gyro_threshold_rad_s * config.gyro_threshold_rad_s;
  accel_deviation_sq_ = config.accel_deviation_m_s2 * config.accel_deviation_m_s2;
}

}  // namespace hesa::estimation

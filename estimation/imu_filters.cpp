#include "estimation/imu_filters.hpp"

#include <cmath>

namespace hesa::estimation {

void describe(schema::Section& s, ImuFiltersConfig& c) {
  s.real("sample_rate_hz", c.sample_rate_hz, 10.0, 8000.0,
         "nominal device sample rate the filters are designed for", 200.0);
  s.boolean("accel_lowpass_enabled", c.accel_lowpass_enabled,
            "second-order low-pass on the accelerometer", true);
  s.real("accel_cutoff_hz", c.accel_cutoff_hz, 0.1, 4000.0, "accelerometer low-pass cut-off", 20.0);
  s.boolean("gyro_lowpass_enabled", c.gyro_lowpass_enabled,
            "second-order low-pass band limit on the gyroscope", true);
  s.real("gyro_cutoff_hz", c.gyro_cutoff_hz, 0.1, 4000.0, "gyroscope band-limit cut-off", 40.0);
  s.boolean("gyro_threshold_enabled", c.gyro_threshold_enabled,
            "thesis threshold filter: gyro axes below the threshold read 0", false);
  s.real("gyro_threshold_rad_s", c.gyro_threshold_rad_s, 0.0, 0.2,
         "threshold of the gyro threshold filter", 0.0087);
}

ImuFilters::ImuFilters(const ImuFiltersConfig& c) : config_(c) {
  if (c.accel_lowpass_enabled) accel_.c = design_lowpass(c.accel_cutoff_hz, c.sample_rate_hz);
  if (c.gyro_lowpass_enabled) gyro_.c = design_lowpass(c.gyro_cutoff_hz, c.sample_rate_hz);
}

}  // namespace hesa::estimation

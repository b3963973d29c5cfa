// Temperature sensitivity (thesis 2.5.1, Table 2.2): the least-squares line value = slope·T +
// intercept per axis, over a log in which the device temperature changes (heat gun, chamber).
#pragma once

#include <vector>

namespace hesa::analysis {

struct TemperatureFit {
  double slope_per_c = 0.0;  ///< the value's unit per °C
  double intercept = 0.0;    ///< the value at 0 °C (as in Table 2.2)
  double r_squared = 0.0;    ///< share of the variance the line explains
  double temperature_min_c = 0.0, temperature_max_c = 0.0;
};

/// Throws std::invalid_argument when the sizes differ, fewer than 3 samples, or the temperature
/// does not change (span below min_span_c: the slope would be noise).
TemperatureFit fit_temperature(const std::vector<double>& value,
                               const std::vector<double>& temperature_c, double min_span_c = 2.0);

}  // namespace hesa::analysis

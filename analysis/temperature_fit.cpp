#include "analysis/temperature_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hesa::analysis {

TemperatureFit fit_temperature(const std::vector<double>& value,
                               const std::vector<double>& temperature_c, double min_span_c) {
  const std::size_t n = value.size();
  if (n != temperature_c.size() || n < 3) {
    throw std::invalid_argument("fit_temperature: need matching series of at least 3 samples");
  }
  TemperatureFit out;
  const auto [lo, hi] = std::minmax_element(temperature_c.begin(), temperature_c.end());
  out.temperature_min_c = *lo;
  out.temperature_max_c = *hi;
  if (!(out.temperature_max_c - out.temperature_min_c >= min_span_c)) {
    throw std::invalid_argument("fit_temperature: the temperature spans only " +
                                std::to_string(out.temperature_max_c - out.temperature_min_c) +
                                " °C (need ≥ " + std::to_string(min_span_c) +
                                " °C: record while heating or cooling the device)");
  }
  double mt = 0, mv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += temperature_c[i];
    mv += value[i];
  }
  mt /= static_cast<double>(n);
  mv /= static_cast<double>(n);
  double stt = 0, stv = 0, svv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dt = temperature_c[i] - mt;
    const double dv = value[i] - mv;
    stt += dt * dt;
    stv += dt * dv;
    svv += dv * dv;
  }
  out.slope_per_c = stv / stt;
  out.intercept = mv - out.slope_per_c * mt;
  out.r_squared = svv > 0.0 ? (stv * stv) / (stt * svv) : 0.0;
  return out;
}

}  // namespace hesa::analysis

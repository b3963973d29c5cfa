#include "estimation/biquad.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/units.hpp"

namespace hesa::estimation {

namespace {

void check(double cutoff_hz, double rate_hz, double q) {
  if (!(rate_hz > 0.0) || !(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * rate_hz) || !(q > 0.0)) {
    throw std::invalid_argument("biquad: cut-off " + std::to_string(cutoff_hz) +
                                " Hz must lie in (0, " + std::to_string(0.5 * rate_hz) +
                                ") Hz for a sample rate of " + std::to_string(rate_hz) +
                                " Hz; lower the cut-off or fix filters.sample_rate_hz");
  }
}

}  // namespace

BiquadCoefficients design_lowpass(double cutoff_hz, double rate_hz, double q) {
  check(cutoff_hz, rate_hz, q);
  const double w0 = 2.0 * kPi * cutoff_hz / rate_hz;
  const double alpha = std::sin(w0) / (2.0 * q);
  const double c = std::cos(w0);
  const double a0 = 1.0 + alpha;
  BiquadCoefficients k;
  k.b0 = (1.0 - c) / 2.0 / a0;
  k.b1 = (1.0 - c) / a0;
  k.b2 = k.b0;
  k.a1 = -2.0 * c / a0;
  k.a2 = (1.0 - alpha) / a0;
  return k;
}

BiquadCoefficients design_highpass(double cutoff_hz, double rate_hz, double q) {
  check(cutoff_hz, rate_hz, q);
  const double w0 = 2.0 * kPi * cutoff_hz / rate_hz;
  const double alpha = std::sin(w0) / (2.0 * q);
  const double c = std::cos(w0);
  const double a0 = 1.0 + alpha;
  BiquadCoefficients k;
  k.b0 = (1.0 + c) / 2.0 / a0;
  k.b1 = -(1.0 + c) / a0;
  k.b2 = k.b0;
  k.a1 = -2.0 * c / a0;
  k.a2 = (1.0 - alpha) / a0;
  return k;
}

}  // namespace hesa::estimation

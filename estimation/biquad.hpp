// Second-order IIR section (transposed direct form II) and its design from a cut-off
// (bilinear transform with pre-warping; RBJ audio-EQ cookbook forms).
#pragma once

namespace hesa::estimation {

struct BiquadCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;  ///< a0 normalised to 1
};

/// Butterworth-type low-pass (q = 1/√2). Throws std::invalid_argument unless
/// 0 < cutoff_hz < 0.5·sample_rate_hz.
BiquadCoefficients design_lowpass(double cutoff_hz, double sample_rate_hz, double q = 0.70710678118654752);
/// Second-order high-pass, same conditions.
BiquadCoefficients design_highpass(double cutoff_hz, double sample_rate_hz, double q = 0.70710678118654752);

class Biquad {
 public:
  Biquad() = default;
  explicit Biquad(const BiquadCoefficients& c) : c_(c) {}
  /// rt-safe.
  double step(double x) noexcept {
    const double y = c_.b0 * x + z1_;
    z1_ = c_.b1 * x - c_.a1 * y + z2_;
    z2_ = c_.b2 * x - c_.a2 * y;
    return y;
  }
  /// rt-safe. Sets the state to the steady state of a constant input x (no start transient).
  void prime(double x) noexcept {
    const double dc = (c_.b0 + c_.b1 + c_.b2) / (1.0 + c_.a1 + c_.a2);
    const double y = dc * x;
    z2_ = c_.b2 * x - c_.a2 * y;
    z1_ = y - c_.b0 * x;
  }
  const BiquadCoefficients& coefficients() const noexcept { return c_; }

 private:
  BiquadCoefficients c_;
  double z1_ = 0.0;
  double z2_ = 0.0;
};

}  // namespace hesa::estimation

// One-sided power spectral density by Welch's method (Hann window, 50 % overlap, mean removed
// per segment) and the log-log slope fit of thesis 2.5.3 (Tables 2.7/2.8: S(f) ∝ f^slope over
// the band above 1 Hz, where white measurement noise should give a flat spectrum, slope 0).
//
// Analysis tool, not rt code: allocates.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace hesa::analysis {

struct WelchConfig {
  /// Segment length in seconds; rounded up to a power of two samples.
  double segment_s = 4.0;
  double slope_fit_min_hz = 1.0;        ///< thesis: the PSD is flat above 1 Hz
  double slope_fit_max_fraction = 0.8;  ///< … up to this fraction of the Nyquist frequency
};

struct PowerSpectrum {
  std::vector<double> frequency_hz;  ///< 0 … fs/2 in steps fs/nfft
  std::vector<double> density;       ///< one-sided, unit²/Hz
  std::size_t segment_samples = 0;
  std::size_t segments = 0;
};

/// Forward DFT A_k = Σ a_i·e^{−2πi·ik/n} of one size n (a power of two), radix 2 with the
/// twiddle factors and the bit-reversal permutation computed once (direct cos/sin, not a
/// recurrence). Build it once, transform many segments.
class FftPlan {
 public:
  /// Throws std::invalid_argument when n is not a power of two.
  explicit FftPlan(std::size_t n);
  std::size_t size() const noexcept { return n_; }
  /// In place on a[0 … n).
  void transform(std::complex<double>* a) const noexcept;

 private:
  std::size_t n_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> swaps_;  ///< bit reversal, i < j
  /// Stage with half-length h (1, 2, 4, …, n/2): twiddles e^{−iπk/h}, k < h, at [h − 1, 2h − 1).
  std::vector<std::complex<double>> twiddle_;
};

/// In-place FFT (size a power of two; throws std::invalid_argument otherwise): FftPlan(n) once.
void fft_in_place(std::vector<std::complex<double>>& a);

/// Welch PSD of y sampled at rate_hz. Throws std::invalid_argument when y is shorter than one
/// segment or rate_hz ≤ 0. White noise of variance σ² gives a density of 2σ²/fs.
PowerSpectrum welch_psd(const std::vector<double>& y, double rate_hz, const WelchConfig& config);

struct SpectrumSummary {
  double slope = 0.0;         ///< S ∝ f^slope over the fit band (thesis Tables 2.7/2.8)
  double mean_density = 0.0;  ///< mean S over the fit band, unit²/Hz
  /// √(mean S) — the white-noise density, unit/√Hz (gyro: ARW; accel: VRW, IEEE 952)
  double noise_density = 0.0;
  double fit_min_hz = 0.0, fit_max_hz = 0.0;
};

SpectrumSummary summarise_spectrum(const PowerSpectrum& psd, double rate_hz,
                                   const WelchConfig& config);

}  // namespace hesa::analysis

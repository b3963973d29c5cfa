#include "analysis/noise_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "analysis/allan_deviation.hpp"

namespace hesa::analysis {

FftPlan::FftPlan(std::size_t n) : n_(n) {
  if (n == 0 || (n & (n - 1)) != 0 || n > (std::size_t{1} << 31)) {
    throw std::invalid_argument("fft_in_place: size " + std::to_string(n) +
                                " is not a power of two (up to 2^31)");
  }
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) swaps_.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  }
  twiddle_.resize(n > 1 ? n - 1 : 0);
  for (std::size_t h = 1; h < n; h <<= 1) {
    for (std::size_t k = 0; k < h; ++k) {
      const double angle = -std::numbers::pi * static_cast<double>(k) / static_cast<double>(h);
      twiddle_[h - 1 + k] = {std::cos(angle), std::sin(angle)};
    }
  }
}

namespace {

struct Cx {
  double re, im;
};
inline Cx operator+(Cx a, Cx b) noexcept { return {a.re + b.re, a.im + b.im}; }
inline Cx operator-(Cx a, Cx b) noexcept { return {a.re - b.re, a.im - b.im}; }
// Plain product: std::complex's operator* checks for NaN/Inf (C Annex G) on every call.
inline Cx operator*(Cx a, Cx w) noexcept {
  return {a.re * w.re - a.im * w.im, a.re * w.im + a.im * w.re};
}

}  // namespace

void FftPlan::transform(std::complex<double>* a) const noexcept {
  for (const auto& [i, j] : swaps_) std::swap(a[i], a[j]);
  // std::complex<double> is layout-compatible with double[2] ([complex.numbers]).
  Cx* x = reinterpret_cast<Cx*>(a);
  const Cx* tw = reinterpret_cast<const Cx*>(twiddle_.data());
  const std::size_t n = n_;
  std::size_t h = 1;
  // Two radix-2 stages (half-lengths h and 2h) per pass over the data: the same butterflies
  // as one stage at a time, with half the loads and stores.
  for (; 4 * h <= n; h *= 4) {
    const Cx* w1 = tw + (h - 1);
    const Cx* w2 = tw + (2 * h - 1);
    for (std::size_t block = 0; block < n; block += 4 * h) {
      Cx* p = x + block;
      for (std::size_t k = 0; k < h; ++k) {
        const Cx x0 = p[k], x1 = p[k + h], x2 = p[k + 2 * h], x3 = p[k + 3 * h];
        const Cx t1 = x1 * w1[k];
        const Cx t3 = x3 * w1[k];
        const Cx a0 = x0 + t1, a1 = x0 - t1, a2 = x2 + t3, a3 = x2 - t3;
        const Cx t2 = a2 * w2[k];
        const Cx t4 = a3 * w2[k + h];
        p[k] = a0 + t2;
        p[k + 2 * h] = a0 - t2;
        p[k + h] = a1 + t4;
        p[k + 3 * h] = a1 - t4;
      }
    }
  }
  if (h < n) {  // an odd number of stages: the last one (h = n/2) alone
    const Cx* w = tw + (h - 1);
    for (std::size_t k = 0; k < h; ++k) {
      const Cx u = x[k];
      const Cx t = x[k + h] * w[k];
      x[k] = u + t;
      x[k + h] = u - t;
    }
  }
}

void fft_in_place(std::vector<std::complex<double>>& a) {
  const FftPlan plan(a.size());
  plan.transform(a.data());
}

PowerSpectrum welch_psd(const std::vector<double>& y, double rate_hz, const WelchConfig& config) {
  if (!(rate_hz > 0.0) || !(config.segment_s > 0.0)) {
    throw std::invalid_argument("welch_psd: rate_hz and segment_s must be > 0");
  }
  std::size_t nfft = 8;
  while (static_cast<double>(nfft) < config.segment_s * rate_hz) nfft <<= 1;
  if (y.size() < nfft) {
    throw std::invalid_argument("welch_psd: " + std::to_string(y.size()) +
                                " samples are shorter than one segment of " + std::to_string(nfft));
  }
  std::vector<double> window(nfft);
  double window_power = 0.0;
  for (std::size_t i = 0; i < nfft; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                     static_cast<double>(nfft));
    window_power += window[i] * window[i];
  }
  PowerSpectrum out;
  out.segment_samples = nfft;
  const std::size_t bins = nfft / 2 + 1;
  out.density.assign(bins, 0.0);
  // Two real segments per complex FFT (z = a + i·b; A_k = (Z_k + conj Z_{N−k})/2, …).
  std::vector<std::complex<double>> z(nfft);
  const FftPlan plan(nfft);
  const std::size_t hop = nfft / 2;
  std::vector<std::size_t> starts;
  for (std::size_t s = 0; s + nfft <= y.size(); s += hop) starts.push_back(s);
  auto segment_mean = [&](std::size_t s) {
    double m = 0.0;
    for (std::size_t i = 0; i < nfft; ++i) m += y[s + i];
    return m / static_cast<double>(nfft);
  };
  for (std::size_t p = 0; p < starts.size(); p += 2) {
    const bool pair = p + 1 < starts.size();
    const std::size_t sa = starts[p];
    const double ma = segment_mean(sa);
    const std::size_t sb = pair ? starts[p + 1] : 0;
    const double mb = pair ? segment_mean(sb) : 0.0;
    for (std::size_t i = 0; i < nfft; ++i) {
      const double a = (y[sa + i] - ma) * window[i];
      const double b = pair ? (y[sb + i] - mb) * window[i] : 0.0;
      z[i] = {a, b};
    }
    plan.transform(z.data());
    for (std::size_t k = 0; k < bins; ++k) {
      const std::complex<double> zk = z[k];
      const std::complex<double> zc = std::conj(z[k == 0 ? 0 : nfft - k]);
      const std::complex<double> fa = 0.5 * (zk + zc);
      const std::complex<double> fb = std::complex<double>(0.0, -0.5) * (zk - zc);
      out.density[k] += std::norm(fa) + (pair ? std::norm(fb) : 0.0);
    }
  }
  out.segments = starts.size();
  const double scale = 1.0 / (rate_hz * window_power * static_cast<double>(out.segments));
  out.frequency_hz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const bool edge = k == 0 || k == bins - 1;
    out.density[k] *= scale * (edge ? 1.0 : 2.0);
    out.frequency_hz[k] = static_cast<double>(k) * rate_hz / static_cast<double>(nfft);
  }
  return out;
}

SpectrumSummary summarise_spectrum(const PowerSpectrum& psd, double rate_hz,
                                   const WelchConfig& config) {
  SpectrumSummary out;
  out.fit_min_hz = config.slope_fit_min_hz;
  out.fit_max_hz = config.slope_fit_max_fraction * rate_hz / 2.0;
  std::size_t first = psd.frequency_hz.size(), last = 0;
  for (std::size_t k = 1; k < psd.frequency_hz.size(); ++k) {
    const double f = psd.frequency_hz[k];
    if (f >= out.fit_min_hz && f <= out.fit_max_hz) {
      first = std::min(first, k);
      last = k + 1;
    }
  }
  if (first >= last || last - first < 3) {
    throw std::invalid_argument("summarise_spectrum: fewer than 3 PSD bins between " +
                                std::to_string(out.fit_min_hz) + " and " +
                                std::to_string(out.fit_max_hz) + " Hz");
  }
  out.slope = log_log_slope(psd.frequency_hz, psd.density, first, last);
  double sum = 0.0;
  for (std::size_t k = first; k < last; ++k) sum += psd.density[k];
  out.mean_density = sum / static_cast<double>(last - first);
  out.noise_density = std::sqrt(out.mean_density);
  return out;
}

}  // namespace hesa::analysis

// Drifting bias (thesis 2.1.7 / 2.5.5, eq. 2.7–2.8, Tables 2.11/2.12): after the static bias
// (mean) and a linear bias ramp are removed, a moving average over `window_s` removes the
// measurement noise; the autocorrelation of the averaged series then gives the first-order
// Markov parameters of b_d(i) = φ·b_d(i−1) + ε(i), var(ε) = σ²_bd.
//
// The moving average is taken as block means (window w samples, one value per window): for a
// lag of m ≥ 1 windows the white noise no longer correlates and R(m) = σ_x²·φ^{m·w}·g(φ, w) with
// g = (Σ_{i<w} φ^i)(Σ_{j<w} φ^{−j}) / w² exactly, so φ follows from the decay of ln R(m) and
// σ_x² from its level — unbiased by the averaging. σ²_bd = σ_x²·(1 − φ²).
//
// Analysis tool, not rt code: allocates.
#pragma once

#include <cstddef>
#include <vector>

namespace hesa::analysis {

struct MarkovConfig {
  double window_s = 0.1;             ///< moving-average (block) length
  double fit_until_fraction = 0.2;   ///< fit lags until R(m) falls below this × R(1)
  std::size_t max_lags = 2000;       ///< in windows
  double reference_rate_hz = 100.0;  ///< also report φ, σ²_bd at this sample rate
};

struct MarkovDrift {
  bool found = false;       ///< false when the averaged series shows no positive correlation
  double ramp_per_s = 0.0;  ///< fitted linear bias ramp, unit/s
  double phi = 0.0;         ///< per sample of the log
  double sigma2_bd = 0.0;   ///< drive variance per sample of the log, unit²
  double stationary_variance = 0.0;  ///< σ_x² = σ²_bd / (1 − φ²), unit²
  double correlation_time_s = 0.0;   ///< −dt / ln φ
  double phi_reference = 0.0;        ///< φ at reference_rate_hz (thesis Tables 2.11/2.12)
  double sigma2_bd_reference = 0.0;  ///< σ²_bd at reference_rate_hz
  double moving_average_std = 0.0;   ///< std of the averaged, de-trended series
  std::size_t fitted_lags = 0;
  double window_s = 0.0;               ///< the window actually used (whole samples)
  std::vector<double> average_time_s;  ///< the averaged series (the drift plot)
  std::vector<double> average;
};

/// Throws std::invalid_argument when y holds fewer than 20 windows.
MarkovDrift markov_drift(const std::vector<double>& y, double rate_hz, const MarkovConfig& config);

}  // namespace hesa::analysis

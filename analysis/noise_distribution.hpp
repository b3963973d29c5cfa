// Distribution of the measurement noise (thesis 2.1.6 / 2.5.4, Tables 2.9/2.10): histogram of
// the de-meaned samples, the Gaussian with the sample mean and variance, and normality
// statistics (skewness, excess kurtosis, Jarque–Bera, and the largest gap between the
// histogram's cumulative distribution and the Gaussian's, a binned Kolmogorov–Smirnov distance).
//
// Analysis tool, not rt code: allocates.
#pragma once

#include <cstddef>
#include <vector>

namespace hesa::analysis {

struct HistogramConfig {
  std::size_t bins = 81;
  double half_width_sigmas = 5.0;  ///< bins span mean ± this many standard deviations
};

struct NoiseDistribution {
  double mean = 0.0;
  double variance = 0.0;  ///< sample variance (N − 1), the input's unit² (Tables 2.9/2.10)
  double skewness = 0.0;
  double excess_kurtosis = 0.0;
  /// Jarque–Bera: N/6·(S² + K²/4); χ² with 2 degrees of freedom under normality (5 %: 5.99).
  double jarque_bera = 0.0;
  double ks_distance = 0.0;  ///< max |F_hist − Φ| at the bin edges
  std::vector<double> bin_centre;
  std::vector<double> density;   ///< histogram normalised to a density (unit⁻¹)
  std::vector<double> gaussian;  ///< fitted Gaussian density at the bin centres
  std::size_t outside = 0;       ///< samples beyond the histogram's range
};

/// Throws std::invalid_argument with fewer than 8 samples or a zero variance.
NoiseDistribution noise_distribution(const std::vector<double>& y, const HistogramConfig& config);

}  // namespace hesa::analysis

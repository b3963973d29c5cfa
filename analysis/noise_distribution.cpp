#include "analysis/noise_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hesa::analysis {

NoiseDistribution noise_distribution(const std::vector<double>& y, const HistogramConfig& config) {
  const std::size_t n = y.size();
  if (n < 8 || config.bins < 3 || !(config.half_width_sigmas > 0.0)) {
    throw std::invalid_argument("noise_distribution: need at least 8 samples and 3 bins, got " +
                                std::to_string(n) + " samples");
  }
  long double sum = 0.0L;
  for (double v : y) sum += v;
  const double mean = static_cast<double>(sum / static_cast<long double>(n));
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : y) {
    const double d = v - mean;
    const double d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  const double nd = static_cast<double>(n);
  if (!(m2 > 0.0)) throw std::invalid_argument("noise_distribution: the samples are constant");
  NoiseDistribution out;
  out.mean = mean;
  out.variance = m2 / (nd - 1.0);
  const double pop_var = m2 / nd;
  out.skewness = (m3 / nd) / std::pow(pop_var, 1.5);
  out.excess_kurtosis = (m4 / nd) / (pop_var * pop_var) - 3.0;
  out.jarque_bera =
      nd / 6.0 * (out.skewness * out.skewness + out.excess_kurtosis * out.excess_kurtosis / 4.0);

  const double sigma = std::sqrt(out.variance);
  const double lo = mean - config.half_width_sigmas * sigma;
  const double width = 2.0 * config.half_width_sigmas * sigma / static_cast<double>(config.bins);
  // Integer counts (exact, as the double counts were) in four interleaved tables: successive
  // samples that fall in the same bin do not wait for each other's increment.
  std::vector<std::uint64_t> tables(4 * config.bins, 0);
  std::size_t below = 0, above = 0;
  const double bins_d = static_cast<double>(config.bins);
  const auto bin = [&](double v, std::uint64_t* table) {
    // The bin is floor(q); for finite q, floor(q) < 0 ⇔ q < 0 and floor(q) ≥ bins ⇔ q ≥ bins
    // (bins is an integer), and for 0 ≤ q < bins the truncating cast is the floor.
    const double q = (v - lo) / width;
    if (q < 0.0) {
      ++below;
    } else if (q >= bins_d) {
      ++above;
    } else {
      ++table[static_cast<std::size_t>(q)];
    }
  };
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (std::size_t j = 0; j < 4; ++j) bin(y[i + j], tables.data() + j * config.bins);
  }
  for (; i < n; ++i) bin(y[i], tables.data());
  out.outside = below + above;
  std::vector<double> counts(config.bins);
  for (std::size_t b = 0; b < config.bins; ++b) {
    counts[b] = static_cast<double>(tables[b] + tables[config.bins + b] +
                                    tables[2 * config.bins + b] + tables[3 * config.bins + b]);
  }
  out.bin_centre.resize(config.bins);
  out.density.resize(config.bins);
  out.gaussian.resize(config.bins);
  double cumulative = static_cast<double>(below);
  const auto phi = [&](double x) {
    return 0.5 * std::erfc(-(x - mean) / (sigma * std::sqrt(2.0)));
  };
  out.ks_distance = std::abs(cumulative / nd - phi(lo));
  for (std::size_t b = 0; b < config.bins; ++b) {
    const double c = lo + (static_cast<double>(b) + 0.5) * width;
    out.bin_centre[b] = c;
    out.density[b] = counts[b] / (nd * width);
    out.gaussian[b] = std::exp(-0.5 * (c - mean) * (c - mean) / out.variance) /
                      (sigma * std::sqrt(2.0 * std::numbers::pi));
    cumulative += counts[b];
    const double edge = lo + static_cast<double>(b + 1) * width;
    out.ks_distance = std::max(out.ks_distance, std::abs(cumulative / nd - phi(edge)));
  }
  return out;
}

}  // namespace hesa::analysis

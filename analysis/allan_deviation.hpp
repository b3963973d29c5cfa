// Overlapping Allan deviation over log-spaced averaging times (IEEE Std 952-1997 annex C,
// thesis appendix A1), with the thesis's reading of the curve (2.5.2: point A, slope A,
// point B = bias instability, slope B) and the IEEE noise terms fitted to it.
//
// Analysis tool, not rt code: allocates.
#pragma once

#include <cstddef>
#include <vector>

namespace hesa::analysis {

struct AllanConfig {
  std::size_t points_per_decade = 8;  ///< log-spaced cluster sizes m (distinct integers)
  /// Largest cluster: m ≤ N / this (fewer clusters make the deviation too uncertain).
  std::size_t min_clusters = 9;
  /// Cluster starts step by max(1, m / this) (0: every sample, the fully overlapping estimator).
  std::size_t overlap_stride_divisor = 16;
};

struct AllanCurve {
  std::vector<double> tau_s;
  std::vector<double> deviation;      ///< σ(τ), the unit of the input
  std::vector<double> cluster_count;  ///< number of independent clusters N/m at each τ
};

/// Overlapping Allan deviation of y sampled at interval dt_s: with x the running sum,
///   σ²(τ = m·dt) = Σ_k (x_{k+2m} − 2x_{k+m} + x_k)² / (2 m² K), over the K starts k
/// (every k for m ≤ overlap_stride_divisor, else every m / divisor-th).
/// Throws std::invalid_argument with fewer than 3·min_clusters samples or dt_s ≤ 0.
AllanCurve allan_deviation(const std::vector<double>& y, double dt_s, const AllanConfig& config);

/// The thesis's four points and the IEEE Std 952 terms read off one curve.
struct AllanSummary {
  double point_a = 0.0;  ///< σ at the shortest τ (one sample), the input's unit
  double point_a_tau_s = 0.0;
  double slope_a = 0.0;  ///< log-log slope before the dip (white noise: −½)
  /// The dip (thesis: bias stability): the lowest point before the first point the curve rises from
  /// over the next two points by more than twice the estimate's scatter σ/√(2(N/m − 1)), else the
  /// global minimum.
  double point_b = 0.0;
  double point_b_tau_s = 0.0;
  double slope_b = 0.0;  ///< log-log slope after the dip (rate random walk: +½); NaN if
                         ///< the curve has fewer than 3 points after the minimum
  /// IEEE Std 952: random walk coefficient N = σ(1 s) of the τ^−½ line fitted to the first
  /// decade, unit·√s (gyro: angle random walk; accel: velocity random walk).
  double random_walk = 0.0;
  /// Bias instability B = σ_min / √(2 ln2 / π) = σ_min / 0.6643, the input's unit.
  double bias_instability = 0.0;
  /// Rate random walk K: the τ^+½ line σ = K·√(τ/3) through the curve after the minimum,
  /// unit/√s (NaN when slope B is NaN).
  double rate_random_walk = 0.0;
  /// Rate ramp R: the τ^+1 line σ = R·τ/√2 fitted to the same part, unit/s (NaN likewise).
  double rate_ramp = 0.0;
};

/// Reads a curve (see AllanSummary). Slope A: least squares over τ ≤ min(10·τ0, τ_min/3),
/// (slope B and the +½ / +1 lines use only τ with at least 20 clusters, when 3 such remain)
/// at least the first three points; slope B: least squares over τ ≥ 3·τ_min (or the points after
/// the minimum when that leaves fewer than three). Throws std::invalid_argument on < 3 points.
AllanSummary summarise_allan(const AllanCurve& curve);

/// Least-squares slope of log10(y) on log10(x) over the index range [first, last).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                     std::size_t last);

}  // namespace hesa::analysis

#include "analysis/allan_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hesa::analysis {

AllanCurve allan_deviation(const std::vector<double>& y, double dt_s, const AllanConfig& config) {
  const std::size_t n = y.size();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("allan_deviation: sample interval must be > 0, got " +
                                std::to_string(dt_s));
  }
  const std::size_t min_clusters = std::max<std::size_t>(config.min_clusters, 2);
  if (n < 3 * min_clusters || config.points_per_decade == 0) {
    throw std::invalid_argument("allan_deviation: " + std::to_string(n) +
                                " samples are too few (need at least " +
                                std::to_string(3 * min_clusters) + ")");
  }
  // Running sum (in long double: one hour at 1 kHz sums 3.6e6 values).
  std::vector<double> x(n + 1);
  long double acc = 0.0L;
  x[0] = 0.0;
  // Remove the mean first so the running sum stays small (σ² is invariant to an offset).
  long double mean = 0.0L;
  for (double v : y) mean += v;
  mean /= static_cast<long double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    acc += static_cast<long double>(y[i]) - mean;
    x[i + 1] = static_cast<double>(acc);
  }
  // The cluster sizes m (distinct integers, log-spaced) and their start strides.
  struct Cluster {
    std::size_t m, stride;
    double sum = 0.0;
    std::size_t terms = 0;
  };
  std::vector<Cluster> clusters;
  const std::size_t m_max = n / min_clusters;
  std::size_t last_m = 0;
  const double step = 1.0 / static_cast<double>(config.points_per_decade);
  for (double e = 0.0;; e += step) {
    const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, e)));
    if (m > m_max) break;
    if (m == last_m) continue;
    last_m = m;
    // Every start k for small m; for m > overlap_stride_divisor a stride of m / divisor: the
    // clusters still overlap by (1 − 1/divisor), and the estimate keeps the confidence of the
    // fully overlapping one to within a few per cent at a fraction of the work.
    const std::size_t stride = config.overlap_stride_divisor == 0
                                   ? 1
                                   : std::max<std::size_t>(1, m / config.overlap_stride_divisor);
    clusters.push_back({m, stride});
  }
  for (Cluster& cl : clusters) cl.terms = (n - 2 * cl.m) / cl.stride + 1;  // k ≤ n − 2m
  const double* p = x.data();
  const auto term = [p](std::size_t k, std::size_t m) {
    const double d = p[k + 2 * m] - 2.0 * p[k + m] + p[k];
    return d * d;
  };
  // Each m sums its terms in increasing k with its own accumulator, so the result does not
  // depend on how the loops are arranged. Four sizes run side by side: four independent
  // additions (and memory streams) per step instead of one dependent chain per term.
  for (std::size_t c = 0; c < clusters.size(); c += 4) {
    const std::size_t members = std::min<std::size_t>(4, clusters.size() - c);
    Cluster* g = clusters.data() + c;
    double sums[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t common = g[0].terms;
    for (std::size_t j = 1; j < members; ++j) common = std::min(common, g[j].terms);
    if (members == 4) {
      const std::size_t m0 = g[0].m, m1 = g[1].m, m2 = g[2].m, m3 = g[3].m;
      const std::size_t s0 = g[0].stride, s1 = g[1].stride, s2 = g[2].stride, s3 = g[3].stride;
      for (std::size_t t = 0; t < common; ++t) {
        sums[0] += term(t * s0, m0);
        sums[1] += term(t * s1, m1);
        sums[2] += term(t * s2, m2);
        sums[3] += term(t * s3, m3);
      }
    } else {
      for (std::size_t t = 0; t < common; ++t) {
        for (std::size_t j = 0; j < members; ++j) sums[j] += term(t * g[j].stride, g[j].m);
      }
    }
    for (std::size_t j = 0; j < members; ++j) {
      for (std::size_t t = common; t < g[j].terms; ++t) sums[j] += term(t * g[j].stride, g[j].m);
      g[j].sum = sums[j];
    }
  }
  AllanCurve curve;
  for (const Cluster& cl : clusters) {
    const double md = static_cast<double>(cl.m);
    const double var = cl.sum / (2.0 * md * md * static_cast<double>(cl.terms));
    curve.tau_s.push_back(md * dt_s);
    curve.deviation.push_back(std::sqrt(var));
    curve.cluster_count.push_back(static_cast<double>(n) / md);
  }
  return curve;
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                     std::size_t last) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  double count = 0;
  for (std::size_t i = first; i < last; ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0)) continue;
    const double lx = std::log10(x[i]);
    const double ly = std::log10(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    count += 1;
  }
  const double den = count * sxx - sx * sx;
  if (count < 2 || den <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (count * sxy - sx * sy) / den;
}

namespace {

/// Least-squares coefficient c of log y = log c + p·log x with the slope p fixed.
double fixed_slope_coefficient(const std::vector<double>& x, const std::vector<double>& y,
                               std::size_t first, std::size_t last, double p) {
  double s = 0.0;
  double count = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    s += std::log(y[i]) - p * std::log(x[i]);
    count += 1;
  }
  return count > 0 ? std::exp(s / count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

AllanSummary summarise_allan(const AllanCurve& curve) {
  const std::size_t n = curve.tau_s.size();
  if (n < 3 || curve.deviation.size() != n) {
    throw std::invalid_argument("summarise_allan: the curve needs at least 3 points, has " +
                                std::to_string(n));
  }
  const auto& t = curve.tau_s;
  const auto& s = curve.deviation;
  AllanSummary out;
  out.point_a = s[0];
  out.point_a_tau_s = t[0];
  // The dip: the first point the curve rises from over its next two points (a Markov bias
  // makes the curve fall again far beyond its correlation time, so the global minimum can sit
  // at the tail); the global minimum when it never rises.
  std::size_t i_min = static_cast<std::size_t>(std::min_element(s.begin(), s.end()) - s.begin());
  for (std::size_t i = 0; i + 2 < n; ++i) {
    // A rise beyond the estimate's own scatter (≈ σ/√(2(N/m − 1)), two of those).
    const auto rises = [&](std::size_t j) {
      const double clusters = curve.cluster_count.size() == n ? curve.cluster_count[j] : 1e300;
      return s[j] > s[i] * (1.0 + 2.0 / std::sqrt(std::max(2.0 * (clusters - 1.0), 1.0)));
    };
    if (rises(i + 1) && rises(i + 2)) {  // the dip: the lowest point up to that rise
      i_min = static_cast<std::size_t>(
          std::min_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(i + 1)) - s.begin());
      break;
    }
  }
  out.point_b = s[i_min];
  out.point_b_tau_s = t[i_min];
  out.bias_instability = s[i_min] / std::sqrt(2.0 * std::log(2.0) / std::numbers::pi);

  // Before the dip: τ ≤ min(10·τ0, τ_min/3), at least three points.
  const double a_end_tau = std::min(10.0 * t[0], t[i_min] / 3.0);
  std::size_t a_last = 0;
  while (a_last < n && t[a_last] <= a_end_tau * (1.0 + 1e-9)) ++a_last;
  a_last = std::max<std::size_t>(a_last, std::min<std::size_t>(3, n));
  out.slope_a = log_log_slope(t, s, 0, a_last);
  out.random_walk = fixed_slope_coefficient(t, s, 0, a_last, -0.5);  // σ(1 s) of the −½ line

  // After the dip: τ ≥ 3·τ_min, or all points after the minimum.
  std::size_t b_first = i_min;
  while (b_first < n && t[b_first] < 3.0 * t[i_min]) ++b_first;
  if (n - b_first < 3) b_first = i_min + 1;
  // The last points rest on few clusters: fit only where N/m ≥ 20 when that leaves three.
  std::size_t b_last = n;
  while (b_last > b_first + 3 && curve.cluster_count.size() == n &&
         curve.cluster_count[b_last - 1] < 20.0) {
    --b_last;
  }
  if (n > b_first && n - b_first >= 3) {
    out.slope_b = log_log_slope(t, s, b_first, b_last);
    // σ = K √(τ/3)  ⇒  K = c·√3 with c the coefficient of the τ^½ line.
    out.rate_random_walk = fixed_slope_coefficient(t, s, b_first, b_last, 0.5) * std::sqrt(3.0);
    // σ = R τ/√2  ⇒  R = c·√2.
    out.rate_ramp = fixed_slope_coefficient(t, s, b_first, b_last, 1.0) * std::sqrt(2.0);
  } else {
    out.slope_b = out.rate_random_walk = out.rate_ramp = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace hesa::analysis

#include "analysis/markov_drift.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hesa::analysis {

MarkovDrift markov_drift(const std::vector<double>& y, double rate_hz, const MarkovConfig& config) {
  if (!(rate_hz > 0.0) || !(config.window_s > 0.0)) {
    throw std::invalid_argument("markov_drift: rate_hz and window_s must be > 0");
  }
  const std::size_t w =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(config.window_s * rate_hz)));
  const std::size_t blocks = y.size() / w;
  if (blocks < 20) {
    throw std::invalid_argument("markov_drift: " + std::to_string(y.size()) +
                                " samples are fewer than 20 windows of " + std::to_string(w));
  }
  const double dt = 1.0 / rate_hz;
  MarkovDrift out;
  out.window_s = static_cast<double>(w) * dt;
  // Block means, then remove the least-squares line (static bias + ramp).
  std::vector<double> b(blocks);
  std::vector<double> t(blocks);
  for (std::size_t j = 0; j < blocks; ++j) {
    double s = 0.0;
    for (std::size_t i = 0; i < w; ++i) s += y[j * w + i];
    b[j] = s / static_cast<double>(w);
    t[j] = (static_cast<double>(j * w) + 0.5 * static_cast<double>(w - 1)) * dt;
  }
  double st = 0, sb = 0, stt = 0, stb = 0;
  for (std::size_t j = 0; j < blocks; ++j) {
    st += t[j];
    sb += b[j];
    stt += t[j] * t[j];
    stb += t[j] * b[j];
  }
  const double nb = static_cast<double>(blocks);
  out.ramp_per_s = (nb * stb - st * sb) / (nb * stt - st * st);
  const double intercept = (sb - out.ramp_per_s * st) / nb;
  double var = 0.0;
  for (std::size_t j = 0; j < blocks; ++j) {
    b[j] -= intercept + out.ramp_per_s * t[j];
    var += b[j] * b[j];
  }
  out.moving_average_std = std::sqrt(var / nb);
  out.average_time_s = t;
  out.average = b;

  // Autocorrelation at lags 1, 2, … until it falls below the fraction of R(1).
  const auto acf = [&](std::size_t m) {
    double s = 0.0;
    for (std::size_t j = 0; j + m < blocks; ++j) s += b[j] * b[j + m];
    return s / nb;
  };
  const std::size_t max_lag = std::min(config.max_lags, blocks / 4);
  std::vector<double> r;
  const double r1 = acf(1);
  if (!(r1 > 0.0)) return out;
  r.push_back(r1);
  for (std::size_t m = 2; m <= max_lag; ++m) {
    const double rm = acf(m);
    if (!(rm > config.fit_until_fraction * r1)) break;
    r.push_back(rm);
  }
  if (r.size() < 2) return out;
  // ln R(m) = c + m·ln φ_w, weighted least squares over m = 1 … r.size(): the error of R̂(m)
  // is about the same at every lag, so that of ln R̂(m) is ∝ 1/R(m) and the weight is R(m)².
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double wk = r[k] * r[k];
    const double x = static_cast<double>(k + 1);
    const double ly = std::log(r[k]);
    sw += wk;
    sx += wk * x;
    sy += wk * ly;
    sxx += wk * x * x;
    sxy += wk * x * ly;
  }
  const double slope = (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
  const double c = (sy - slope * sx) / sw;
  if (!(slope < 0.0)) return out;
  const double phi = std::exp(slope / static_cast<double>(w));
  double sum_pos = 0.0, sum_neg = 0.0;
  for (std::size_t i = 0; i < w; ++i) {
    sum_pos += std::pow(phi, static_cast<double>(i));
    sum_neg += std::pow(phi, -static_cast<double>(i));
  }
  const double g = sum_pos * sum_neg / static_cast<double>(w * w);
  out.found = true;
  out.fitted_lags = r.size();
  out.phi = phi;
  out.stationary_variance = std::exp(c) / g;
  out.sigma2_bd = out.stationary_variance * (1.0 - phi * phi);
  out.correlation_time_s = -dt / std::log(phi);
  out.phi_reference = std::pow(phi, rate_hz / config.reference_rate_hz);
  out.sigma2_bd_reference = out.stationary_variance * (1.0 - out.phi_reference * out.phi_reference);
  return out;
}

}  // namespace hesa::analysis

// Each estimate of the IMU characterisation recovers the known parameter of a synthetic process
// within 5 %: white noise, rate random walk, first-order Markov, a bias ramp, a
// temperature line. Seeded; minutes of data.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/allan_deviation.hpp"
#include "analysis/markov_drift.hpp"
#include "analysis/noise_distribution.hpp"
#include "analysis/noise_spectrum.hpp"
#include "analysis/temperature_fit.hpp"

namespace hesa::analysis {
namespace {

constexpr double kTolerance = 0.05;

std::vector<double> white(std::size_t n, double sigma, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> y(n);
  for (auto& v : y) v = g(rng);
  return y;
}

void expect_within(double estimate, double truth, double tolerance, const char* what) {
  EXPECT_NEAR(estimate / truth, 1.0, tolerance)
      << what << ": estimate " << estimate << ", truth " << truth;
}

TEST(Allan, WhiteNoiseGivesRandomWalkCoefficientPointAAndSlope) {
  const double rate = 1000.0, sigma = 0.2;
  const auto y = white(300'000, sigma, 11);  // 5 min
  const AllanSummary s = summarise_allan(allan_deviation(y, 1.0 / rate, {}));
  expect_within(s.random_walk, sigma * std::sqrt(1.0 / rate), kTolerance, "N = sigma sqrt(dt)");
  expect_within(s.point_a, sigma, kTolerance, "point A");
  EXPECT_NEAR(s.slope_a, -0.5, 0.5 * kTolerance);
}

TEST(Allan, RateRandomWalkGivesK) {
  const double rate = 100.0, k = 0.01;                     // unit/√s
  const auto w = white(360'000, k / std::sqrt(rate), 12);  // q = K √dt per sample
  std::vector<double> y(w.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) y[i] = acc += w[i];
  const AllanSummary s = summarise_allan(allan_deviation(y, 1.0 / rate, {}));
  expect_within(s.rate_random_walk, k, kTolerance, "K");
  EXPECT_NEAR(s.slope_b, 0.5, 0.5 * kTolerance);
}

TEST(Allan, BiasRampGivesRateRampAndDriftRamp) {
  const double rate = 100.0, ramp = 2e-3;  // unit/s
  auto y = white(60'000, 0.05, 13);        // 10 min
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += ramp * static_cast<double>(i) / rate;
  const AllanSummary s = summarise_allan(allan_deviation(y, 1.0 / rate, {}));
  expect_within(s.rate_ramp, ramp, kTolerance, "R (Allan)");
  EXPECT_NEAR(s.slope_b, 1.0, kTolerance);
  const MarkovDrift d = markov_drift(y, rate, {});
  expect_within(d.ramp_per_s, ramp, kTolerance, "ramp (moving average line)");
}

TEST(Allan, MinimumIsTheBiasInstabilityPoint) {
  // White noise plus rate random walk: the minimum of σ(τ) = √(N²/τ + K²τ/3) is at
  // τ* = √3·N/K with σ* = √(2NK/√3).
  const double rate = 100.0, sigma = 0.1, k = 2e-3;
  auto y = white(360'000, sigma, 14);
  const auto w = white(y.size(), k / std::sqrt(rate), 15);
  double acc = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += acc += w[i];
  const AllanSummary s = summarise_allan(allan_deviation(y, 1.0 / rate, {}));
  const double n = sigma / std::sqrt(rate);
  expect_within(s.point_b, std::sqrt(2.0 * n * k / std::sqrt(3.0)), kTolerance, "point B");
  expect_within(s.bias_instability, s.point_b / 0.6643, 0.001, "B = point B / 0.664");
  expect_within(s.random_walk, n, kTolerance, "N with a random walk on top");
}

TEST(Psd, FftMatchesTheDefinition) {
  std::vector<std::complex<double>> a(16);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = {std::sin(0.7 * double(i)), 0.1 * double(i)};
  auto b = a;
  fft_in_place(b);
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::complex<double> sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sum += a[i] * std::polar(1.0, -2.0 * std::numbers::pi * double(k * i) / double(a.size()));
    }
    EXPECT_NEAR(std::abs(b[k] - sum), 0.0, 1e-9);
  }
  std::vector<std::complex<double>> bad(12);
  EXPECT_THROW(fft_in_place(bad), std::invalid_argument);
}

TEST(Psd, WhiteNoiseIsFlatAtTwoSigmaSquaredOverFs) {
  const double rate = 1000.0, sigma = 0.2;
  const auto y = white(300'000, sigma, 16);
  const WelchConfig config;
  const SpectrumSummary s = summarise_spectrum(welch_psd(y, rate, config), rate, config);
  expect_within(s.mean_density, 2.0 * sigma * sigma / rate, kTolerance, "white PSD level");
  EXPECT_NEAR(s.slope, 0.0, 0.05);
}

TEST(Psd, RandomWalkFallsAsOneOverFSquared) {
  const double rate = 100.0;
  const auto w = white(180'000, 0.01, 17);
  std::vector<double> y(w.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) y[i] = acc += w[i];
  WelchConfig config;
  config.slope_fit_max_fraction = 0.3;  // away from the discrete-time roll-off near Nyquist
  const SpectrumSummary s = summarise_spectrum(welch_psd(y, rate, config), rate, config);
  expect_within(s.slope, -2.0, kTolerance, "random walk PSD slope");
}

TEST(Distribution, GaussianVarianceAndNormality) {
  const double sigma = 0.15;
  const NoiseDistribution d = noise_distribution(white(200'000, sigma, 18), {});
  expect_within(d.variance, sigma * sigma, kTolerance, "variance");
  EXPECT_LT(d.jarque_bera, 13.8);  // χ²(2) at 99.9 %
  EXPECT_LT(d.ks_distance, 0.01);
  double integral = 0.0;
  for (std::size_t b = 0; b < d.density.size(); ++b) {
    integral += d.density[b] * (d.bin_centre[1] - d.bin_centre[0]);
  }
  EXPECT_NEAR(integral, 1.0, 1e-3);
}

TEST(Distribution, UniformNoiseIsRefusedAsGaussian) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> y(200'000);
  for (auto& v : y) v = u(rng);
  const NoiseDistribution d = noise_distribution(y, {});
  expect_within(d.variance, 1.0 / 3.0, kTolerance, "uniform variance");
  EXPECT_GT(d.jarque_bera, 1000.0);
  EXPECT_NEAR(d.excess_kurtosis, -1.2, 0.05);
  EXPECT_GT(d.ks_distance, 0.02);
}

TEST(Markov, RecoversPhiAndDriveVarianceUnderWhiteNoise) {
  // The ACF fit's own spread (20 seeds): σ²_bd ±5.5 % (1 sd) over 30 min of this process,
  // ±3.5 % over 60 min; two hours of process time (720 k samples, ~0.1 s) make 5 % a 2σ bound.
  const double rate = 100.0, phi = 0.98, sigma2_bd = 1e-4;
  const std::size_t n = 720'000;
  auto y = white(n, 0.05, 20);
  const auto e = white(n, std::sqrt(sigma2_bd), 21);
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) y[i] += b = phi * b + e[i];
  const MarkovDrift d = markov_drift(y, rate, {});
  ASSERT_TRUE(d.found);
  expect_within(1.0 - d.phi, 1.0 - phi, kTolerance, "1 - phi");
  expect_within(d.sigma2_bd, sigma2_bd, kTolerance, "sigma2_bd");
  expect_within(d.stationary_variance, sigma2_bd / (1.0 - phi * phi), kTolerance, "var(b)");
  expect_within(d.correlation_time_s, -1.0 / (rate * std::log(phi)), kTolerance, "T");
  // The thesis's tables at 100 Hz: the log is at 100 Hz, so the reference values are the same.
  EXPECT_NEAR(d.phi_reference, d.phi, 1e-12);
}

TEST(Markov, RateChangeKeepsTheProcess) {
  // The same process at 1 kHz (φ^(1/10)): its 100 Hz reference values are the 100 Hz ones.
  const double rate = 1000.0, phi100 = 0.98, var_b = 1e-4 / (1.0 - 0.98 * 0.98);
  const double phi = std::pow(phi100, 0.1);
  const std::size_t n = 600'000;  // 10 min
  auto y = white(n, 0.1, 22);
  const auto e = white(n, std::sqrt(var_b * (1.0 - phi * phi)), 23);
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) y[i] += b = phi * b + e[i];
  const MarkovDrift d = markov_drift(y, rate, {});
  ASSERT_TRUE(d.found);
  expect_within(1.0 - d.phi_reference, 1.0 - phi100, kTolerance, "1 - phi at 100 Hz");
  expect_within(d.sigma2_bd_reference, 1e-4, 2 * kTolerance, "sigma2_bd at 100 Hz");
}

TEST(Markov, WhiteNoiseAloneHasNoDrift) {
  const MarkovDrift d = markov_drift(white(100'000, 0.1, 24), 100.0, {});
  if (d.found) {
    // A chance positive lag-1 correlation of the block means: far below the white variance.
    EXPECT_LT(d.stationary_variance, 1e-4);
  }
}

TEST(Temperature, RecoversSlopeAndIntercept) {
  const std::size_t n = 50'000;
  const auto noise = white(n, 0.02, 25);
  std::vector<double> t(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 25.0 + 25.0 * (1.0 - std::exp(-double(i) / 10000.0));
    v[i] = -0.0123 * t[i] + 0.4 + noise[i];
  }
  const TemperatureFit f = fit_temperature(v, t);
  expect_within(f.slope_per_c, -0.0123, kTolerance, "slope");
  expect_within(f.intercept, 0.4, kTolerance, "intercept");
  EXPECT_GT(f.r_squared, 0.9);
  std::vector<double> flat(n, 30.0);
  EXPECT_THROW(fit_temperature(v, flat), std::invalid_argument);
}

TEST(BadInput, ShortOrInvalidSeriesAreRefused) {
  EXPECT_THROW(allan_deviation(std::vector<double>(10, 1.0), 0.01, {}), std::invalid_argument);
  EXPECT_THROW(allan_deviation(white(1000, 1, 1), 0.0, {}), std::invalid_argument);
  EXPECT_THROW(welch_psd(white(100, 1, 1), 100.0, {}), std::invalid_argument);
  EXPECT_THROW(noise_distribution(std::vector<double>(100, 2.0), {}), std::invalid_argument);
  EXPECT_THROW(markov_drift(white(100, 1, 1), 100.0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace hesa::analysis

namespace hesa::analysis {
namespace {

TEST(Allan, StridedOverlapAgreesWithFullOverlap) {
  std::mt19937_64 rng(30);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(200'000);
  double b = 0.0;
  for (auto& v : y) v = 0.1 * g(rng) + (b = 0.999 * b + 0.003 * g(rng));
  AllanConfig full;
  full.overlap_stride_divisor = 0;
  const AllanCurve a = allan_deviation(y, 0.01, full);
  const AllanCurve s = allan_deviation(y, 0.01, {});
  ASSERT_EQ(a.tau_s.size(), s.tau_s.size());
  for (std::size_t i = 0; i < a.tau_s.size(); ++i) {
    EXPECT_NEAR(s.deviation[i] / a.deviation[i], 1.0, 0.03) << "tau " << a.tau_s[i];
  }
}

}  // namespace
}  // namespace hesa::analysis

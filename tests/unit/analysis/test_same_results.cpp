// The fast paths of the characterisation give the results of the plain definitions: the FFT
// plan against the DFT at every size, the four-at-a-time Allan sums against one loop per τ,
// and the threaded device analysis and series building against one thread, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/allan_deviation.hpp"
#include "analysis/imu_characterisation.hpp"
#include "analysis/noise_spectrum.hpp"

namespace hesa::analysis {
namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST(SameResults, FftPlanMatchesTheDftAtEverySize) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t n = 1; n <= 2048; n *= 2) {  // odd and even numbers of radix-2 stages
    std::vector<std::complex<double>> a(n);
    for (auto& v : a) v = {g(rng), g(rng)};
    auto b = a;
    FftPlan(n).transform(b.data());
    std::vector<std::complex<long double>> w(n);  // e^{−2πi·j/n}
    for (std::size_t j = 0; j < n; ++j) {
      const long double angle = -2.0L * std::numbers::pi_v<long double> *
                                static_cast<long double>(j) / static_cast<long double>(n);
      w[j] = {std::cos(angle), std::sin(angle)};
    }
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      std::complex<long double> sum = 0.0L;
      for (std::size_t i = 0; i < n; ++i) {
        sum += std::complex<long double>(a[i].real(), a[i].imag()) * w[(k * i) % n];
      }
      const std::complex<double> ref(static_cast<double>(sum.real()),
                                     static_cast<double>(sum.imag()));
      worst = std::max(worst, std::abs(b[k] - ref));
      scale = std::max(scale, std::abs(ref));
    }
    EXPECT_LT(worst, 1e-13 * std::max(1.0, scale)) << "n = " << n;
  }
  EXPECT_THROW(FftPlan(12), std::invalid_argument);
  EXPECT_THROW(FftPlan(0), std::invalid_argument);
}

// The estimator written as its definition: running sum x (in long double, mean removed), then
// for each τ one loop over the cluster starts.
AllanCurve allan_by_definition(const std::vector<double>& y, double dt_s, const AllanConfig& c) {
  const std::size_t n = y.size();
  long double mean = 0.0L;
  for (double v : y) mean += v;
  mean /= static_cast<long double>(n);
  std::vector<double> x(n + 1, 0.0);
  long double acc = 0.0L;
  for (std::size_t i = 0; i < n; ++i) {
    acc += static_cast<long double>(y[i]) - mean;
    x[i + 1] = static_cast<double>(acc);
  }
  AllanCurve curve;
  std::size_t last_m = 0;
  for (double e = 0.0;; e += 1.0 / static_cast<double>(c.points_per_decade)) {
    const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, e)));
    if (m > n / c.min_clusters) break;
    if (m == last_m) continue;
    last_m = m;
    const std::size_t stride =
        c.overlap_stride_divisor == 0 ? 1 : std::max<std::size_t>(1, m / c.overlap_stride_divisor);
    double sum = 0.0;
    std::size_t terms = 0;
    for (std::size_t k = 0; k + 2 * m <= n; k += stride) {
      const double d = x[k + 2 * m] - 2.0 * x[k + m] + x[k];
      sum += d * d;
      ++terms;
    }
    const double md = static_cast<double>(m);
    curve.tau_s.push_back(md * dt_s);
    curve.deviation.push_back(std::sqrt(sum / (2.0 * md * md * static_cast<double>(terms))));
  }
  return curve;
}

TEST(SameResults, AllanSumsAreTheDefinitionsBitForBit) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(200'003);
  double walk = 0.0;
  for (auto& v : y) v = 3.0 + g(rng) + (walk += 0.01 * g(rng));
  for (const std::size_t divisor : {0u, 4u, 16u}) {
    for (const std::size_t per_decade : {3u, 8u, 20u}) {
      AllanConfig c;
      c.overlap_stride_divisor = divisor;
      c.points_per_decade = per_decade;
      const AllanCurve fast = allan_deviation(y, 0.002, c);
      const AllanCurve ref = allan_by_definition(y, 0.002, c);
      ASSERT_EQ(fast.deviation.size(), ref.deviation.size());
      ASSERT_GT(fast.deviation.size(), 10u);
      for (std::size_t i = 0; i < ref.deviation.size(); ++i) {
        EXPECT_TRUE(same_bits(fast.deviation[i], ref.deviation[i]))
            << "divisor " << divisor << ", " << per_decade << "/decade, τ = " << ref.tau_s[i]
            << ": " << fast.deviation[i] << " vs " << ref.deviation[i];
        EXPECT_TRUE(same_bits(fast.tau_s[i], ref.tau_s[i]));
      }
    }
  }
}

std::vector<DeviceSample> raw_samples(std::size_t n, bool chip2) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<DeviceSample> out(n);
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    DeviceSample& s = out[i];
    s.stamp_ns = static_cast<std::int64_t>(i) * 2'000'000;
    s.seq = static_cast<std::uint16_t>(i + (i > n / 2 ? 3 : 0));  // a gap of 3 lost samples
    s.has_chip2 = chip2;
    b = 0.999 * b + g(rng);
    for (std::size_t a = 0; a < 3; ++a) {
      s.chip1.accel[a] = std::round((a == 2 ? 8192.0 : 0.0) + 20.0 * g(rng) + b);
      s.chip1.gyro[a] = std::round(15.0 * g(rng) + b);
      s.chip2.accel[a] = std::round((a == 2 ? -8192.0 : 0.0) + 20.0 * g(rng) + b);
      s.chip2.gyro[a] = std::round(15.0 * g(rng) - b);
    }
    s.chip1.temperature = -3000.0 + std::round(g(rng));
    s.chip2.temperature = -2900.0;
    if (i == n / 3) s.chip1.gyro[1] = 32767.0;  // one saturated sample
    if (!chip2) s.chip2 = ChipReading{};
  }
  return out;
}

void expect_same_channel(const ChannelCharacterisation& a, const ChannelCharacterisation& b) {
  EXPECT_TRUE(same_bits(a.mean, b.mean));
  EXPECT_EQ(a.allan.deviation, b.allan.deviation);
  EXPECT_TRUE(same_bits(a.allan_summary.point_b, b.allan_summary.point_b));
  EXPECT_EQ(a.psd.density, b.psd.density);
  EXPECT_TRUE(same_bits(a.psd_summary.slope, b.psd_summary.slope));
  EXPECT_TRUE(same_bits(a.distribution.variance, b.distribution.variance));
  EXPECT_EQ(a.distribution.density, b.distribution.density);
  EXPECT_TRUE(same_bits(a.drift.phi, b.drift.phi));
  EXPECT_TRUE(same_bits(a.drift.stationary_variance, b.drift.stationary_variance));
}

TEST(SameResults, ThreadCountChangesNeitherTheSeriesNorTheAnalysis) {
  for (const bool chip2 : {true, false}) {
    const auto raw = raw_samples(300'000, chip2);
    const DeviceSeries one = build_device_series(raw, SampleUnits::kRaw, {}, {}, 1);
    for (const std::size_t threads : {2u, 3u}) {
      const DeviceSeries many = build_device_series(raw, SampleUnits::kRaw, {}, {}, threads);
      EXPECT_EQ(many.sequence_gaps, 3u);
      EXPECT_EQ(many.saturated_samples, 1u);
      EXPECT_EQ(many.sequence_gaps, one.sequence_gaps);
      EXPECT_EQ(many.saturated_samples, one.saturated_samples);
      EXPECT_TRUE(same_bits(many.rate_hz, one.rate_hz));
      for (std::size_t s = 0; s < 3; ++s) {
        EXPECT_EQ(many.source[s].values, one.source[s].values) << "source " << s;
        EXPECT_EQ(many.source[s].temperature_c, one.source[s].temperature_c) << "source " << s;
      }
    }
    CharacterisationConfig serial;
    serial.threads = 1;
    CharacterisationConfig parallel;
    parallel.threads = 2;
    const DeviceCharacterisation a = characterise_device(one, serial);
    const DeviceCharacterisation b = characterise_device(one, parallel);
    for (std::size_t s = 0; s < 3; ++s) {
      ASSERT_EQ(a.source[s].has_value(), chip2 || s == 0);
      ASSERT_EQ(a.source[s].has_value(), b.source[s].has_value());
      if (!a.source[s]) continue;
      for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
        SCOPED_TRACE("source " + std::to_string(s) + " channel " + std::to_string(c));
        expect_same_channel((*a.source[s])[c], (*b.source[s])[c]);
      }
    }
  }
}

TEST(SameResults, FirstBadSampleIsReportedWhicheverThreadMeetsIt) {
  auto raw = raw_samples(300'000, true);
  raw[250'000].chip2.accel[0] = NAN;
  raw[200'000].has_chip2 = false;
  for (const std::size_t threads : {1u, 2u, 4u}) {
    try {
      (void)build_device_series(raw, SampleUnits::kRaw, {}, {}, threads);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(),
                   "build_device_series: sample 200000 lacks chip 2 unlike the first sample");
    }
  }
}

}  // namespace
}  // namespace hesa::analysis

// Static accuracy on the generated one-hour static log (sim/ preset static_1h: on a table,
// constant temperature, no mounting error; the thesis's error model with a 0.4 common-mode
// share). Heading drift of the fused device <= 0.5 deg/h (goal 0.1 deg/h), and the fused
// device's noise and bias instability lower than either chip alone.
//
// Heading: three DeviceEstimators on the torso device's samples, as the controller runs them
// (standing bias calibration over the first 10 s, then rest bias tracking): fused (both chips),
// chip 1 alone, chip 2 alone. Drift = |heading(end) - heading(20 s)| over the elapsed time.
// Noise and bias instability: the conversion and the dual-chip fusion stage (the same
// Mpu6050Converter and DualChipFusion the estimator uses, before the filters, which would
// shape the noise), per axis: white noise = standard deviation of the samples; bias
// instability = minimum of the overlapping Allan deviation / 0.664 (IEEE 952) over the cluster
// times the log resolves to about 10 %: tau <= T/50 (at least 50 independent clusters; the
// relative error of an Allan deviation is about 1/sqrt(2(T/tau - 1)), IEEE 952 annex C).
//
// Why T/50 and not the whole curve: the drifting biases are first-order Markov processes with
// correlation times of 3-50 s (Tables 2.11/2.12), so the Allan deviation has a plateau (the
// bias instability) and then falls again for tau >> the correlation time, where the drift
// averages out like white noise. Taken up to T/9, the minimum lands on the last cluster time
// (328 s, 11 clusters, about +-25 %), a figure of the record's luck rather than of the device.
// On accel x, the axis where chip 2 is not opposed to chip 1, the common-mode share adds
// (fused/chip ratio sqrt((1 + 0.4)/2) = 0.84 for the generator's share 0.4), and a Monte Carlo
// of the generator's x-axis error model (100 one-hour records) had the fused figure below both
// chips' in only 73 % of the hours with tau up to T/9, against 60 of 60 with tau up to T/50
// (mean ratio 0.84 either way). BENCHMARKS.md records the numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "common/units.hpp"
#include "estimation/device_estimator.hpp"
#include "estimation/dual_chip_fusion.hpp"
#include "estimation/mpu6050_converter.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace hesa::test {
namespace {

double heading_rad(const Quat& q) {
  const Vec3 x = q * Vec3::UnitX();
  return std::atan2(x.y(), x.x());
}

double wrap_pi(double a) { return std::remainder(a, 2.0 * kPi); }

/// Bias instability is taken over cluster times with at least this many clusters (see above).
constexpr std::size_t kMinClusters = 50;

struct Stats {
  double std = 0;
  double bias_instability = 0;
  double tau_min_s = 0;
};

Stats stats_of(const std::vector<float>& y, double dt_s) {
  Stats s;
  double mean = 0;
  for (float v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double var = 0;
  for (float v : y) var += (v - mean) * (v - mean);
  s.std = std::sqrt(var / static_cast<double>(y.size() - 1));
  // Overlapping Allan deviation (IEEE 952), from prefix sums; octave-spaced cluster times.
  std::vector<double> c(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) c[i + 1] = c[i] + (y[i] - mean);
  double best = 1e300;
  for (std::size_t m = 1; m <= y.size() / kMinClusters; m *= 2) {
    double sum = 0;
    std::size_t terms = 0;
    for (std::size_t k = 0; k + 2 * m <= y.size(); ++k) {
      const double d = (c[k + 2 * m] - 2.0 * c[k + m] + c[k]) / static_cast<double>(m);
      sum += d * d;
      ++terms;
    }
    const double adev = std::sqrt(0.5 * sum / static_cast<double>(terms));
    if (adev < best) {
      best = adev;
      s.tau_min_s = static_cast<double>(m) * dt_s;
    }
  }
  s.bias_instability = best / 0.664;
  return s;
}

TEST(StaticFusion, OneHourHeadingDriftNoiseAndBiasInstability) {
  sim::GeneratorConfig gen_config;
  gen_config.rate_hz = 200.0;
  const double dt_s = 1.0 / gen_config.rate_hz;
  auto gen = std::make_unique<sim::Generator>(gen_config, sim::resolve_scenario("static_1h"), 1);

  const estimation::DeviceEstimatorConfig config;
  const estimation::DeviceCalibration calibration{};
  // 0 fused, 1 chip 1 alone, 2 chip 2 alone.
  std::array<std::unique_ptr<estimation::DeviceEstimator>, 3> est;
  for (auto& e : est) {
    e = std::make_unique<estimation::DeviceEstimator>(config, calibration);
    e->begin_calibration();
  }
  const estimation::Mpu6050Converter converter(config.conversion);
  const estimation::DualChipFusion fusion(config.fusion);

  std::array<std::array<std::vector<float>, 6>, 3> signal;  // [source][gyro xyz, accel xyz]
  const std::size_t n_expected = static_cast<std::size_t>(3600.0 * gen_config.rate_hz) + 10;
  for (auto& src : signal)
    for (auto& ch : src) ch.reserve(n_expected);

  std::array<double, 3> heading_start{}, heading_unwrapped{}, heading_prev{};
  std::array<double, 3> max_excursion{};
  bool calibrated = false, started = false;
  std::int64_t start_ns = 0, last_ns = 0;
  while (!gen->done()) {
    const sim::TickSamples& t = gen->step();
    for (std::size_t i = 0; i < t.count; ++i) {
      const DeviceSample& s = t.samples[i];
      if (s.device != DeviceId::kTorso) continue;
      DeviceSample c1 = s, c2 = s;
      c1.has_chip2 = false;
      c2.has_chip2 = false;
      c2.chip1 = s.chip2;
      const std::array<const DeviceSample*, 3> in{&s, &c1, &c2};
      for (std::size_t k = 0; k < 3; ++k) est[k]->update(*in[k], SampleUnits::kRaw);
      last_ns = s.stamp_ns;
      const double t_s = ns_to_s(s.stamp_ns);
      if (!calibrated && t_s >= 10.0) {
        for (auto& e : est) ASSERT_TRUE(e->finish_calibration());
        calibrated = true;
      }
      if (calibrated && t_s >= 20.0) {
        for (std::size_t k = 0; k < 3; ++k) {
          const double h = heading_rad(est[k]->state().sensor_to_world);
          if (!started) {
            heading_start[k] = heading_prev[k] = h;
          } else {
            heading_unwrapped[k] += wrap_pi(h - heading_prev[k]);
            heading_prev[k] = h;
            max_excursion[k] = std::max(max_excursion[k], std::abs(heading_unwrapped[k]));
          }
        }
        if (!started) start_ns = s.stamp_ns;
        started = true;
      }
      // Fusion-stage signals (chip 2 mapped into chip 1's axes by the same M).
      const auto a = converter.convert(s.chip1, SampleUnits::kRaw);
      const auto b = converter.convert(s.chip2, SampleUnits::kRaw);
      const auto f = fusion.fuse(a.si, true, &b.si, true);
      const estimation::ImuSi b_in_1{fusion.chip2_to_chip1() * b.si.accel_m_s2,
                                     fusion.chip2_to_chip1() * b.si.gyro_rad_s, 0.0};
      const std::array<const estimation::ImuSi*, 3> src{&f.fused, &a.si, &b_in_1};
      for (std::size_t k = 0; k < 3; ++k) {
        for (int ax = 0; ax < 3; ++ax) {
          signal[k][static_cast<std::size_t>(ax)].push_back(
              static_cast<float>(src[k]->gyro_rad_s[ax]));
          signal[k][static_cast<std::size_t>(ax) + 3].push_back(
              static_cast<float>(src[k]->accel_m_s2[ax]));
        }
      }
    }
  }
  const double hours = ns_to_s(last_ns - start_ns) / 3600.0;
  ASSERT_GT(hours, 0.99);
  const char* names[3] = {"fused", "chip 1", "chip 2"};
  std::array<double, 3> drift{};
  for (std::size_t k = 0; k < 3; ++k) {
    drift[k] = std::abs(heading_unwrapped[k]) * kDegPerRad / hours;
    std::printf("%-7s heading drift %.4f deg/h (max excursion %.4f deg over %.3f h)\n", names[k],
                drift[k], max_excursion[k] * kDegPerRad, hours);
  }
  EXPECT_LE(drift[0], 0.5);  // requirement; goal 0.1 deg/h
  EXPECT_LE(max_excursion[0] * kDegPerRad, 0.5);

  const char* ch_names[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  for (std::size_t ch = 0; ch < 6; ++ch) {
    std::array<Stats, 3> st{};
    for (std::size_t k = 0; k < 3; ++k) st[k] = stats_of(signal[k][ch], dt_s);
    const double unit = ch < 3 ? 1e3 : 1e3;  // mrad/s, mm/s^2
    std::printf(
        "%-7s noise std fused %.3f / chip1 %.3f / chip2 %.3f %s; bias instability "
        "fused %.4f / chip1 %.4f / chip2 %.4f (tau %.0f / %.0f / %.0f s)\n",
        ch_names[ch], st[0].std * unit, st[1].std * unit, st[2].std * unit,
        ch < 3 ? "mrad/s" : "mm/s^2", st[0].bias_instability * unit, st[1].bias_instability * unit,
        st[2].bias_instability * unit, st[0].tau_min_s, st[1].tau_min_s, st[2].tau_min_s);
    const double min_std = std::min(st[1].std, st[2].std);
    const double min_bi = std::min(st[1].bias_instability, st[2].bias_instability);
    EXPECT_LT(st[0].std, min_std) << ch_names[ch];
    EXPECT_LT(st[0].bias_instability, min_bi) << ch_names[ch];
    // Two-sided: the model gives fused variance 0.3 (y, z) and 0.7 (x) of a chip's for the
    // common-mode share 0.4, i.e. std ratios ~0.55 and ~0.84; two independent chips alone
    // would give 0.71. A ratio below 0.4 would mean the fusion removes more than it can.
    EXPECT_GT(st[0].std / min_std, 0.4) << ch_names[ch];
    // The same band for the bias instability: the drift shares the 0.4 common-mode split.
    EXPECT_GT(st[0].bias_instability / min_bi, 0.4) << ch_names[ch];
  }
}

}  // namespace
}  // namespace hesa::test

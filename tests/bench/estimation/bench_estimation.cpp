// Per-device update (conversion, thermal + bias compensation, dual-chip fusion, filters,
// orientation) and the per-tick body update (alignment bookkeeping, both hips).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "device_sample_helpers.hpp"
#include "estimation/body_estimator.hpp"

namespace hesa::estimation {
namespace {

std::vector<DeviceSample> make_log(std::size_t n) {
  std::mt19937 rng(1);
  std::vector<DeviceSample> log;
  for (std::size_t k = 0; k < n; ++k) {
    const double ph = 0.03 * static_cast<double>(k);
    log.push_back(testing::raw_dual_sample(static_cast<std::int64_t>(k) * 5'000'000LL,
                                           Vec3(1.0 * std::sin(ph), 0.5, 9.8 + std::cos(ph)),
                                           Vec3(0.2 * std::sin(ph), 0.1, 2.0 * std::sin(ph)),
                                           Vec3(0.01, 0, 0), Vec3::Zero(), rng));
  }
  return log;
}

void BM_DeviceUpdateDualChipRaw(benchmark::State& st) {
  DeviceCalibration cal;
  cal.thermal.enabled = true;  // thermal polynomial evaluated on both chips
  cal.bias_valid = true;
  DeviceEstimator est(DeviceEstimatorConfig{}, cal);
  auto log = make_log(4096);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(est.update(log[i], SampleUnits::kRaw));
    if (++i == log.size()) {
      // Time runs on: the next pass over the log is 4096 samples later (once per 4096
      // updates, so the loop measures the update rather than a copy of each sample).
      i = 0;
      for (auto& s : log) s.stamp_ns += 4096LL * 5'000'000LL;
    }
  }
  benchmark::DoNotOptimize(est.state().sensor_to_world.coeffs());
}
BENCHMARK(BM_DeviceUpdateDualChipRaw)->Repetitions(10)->ReportAggregatesOnly(true);

// The same with host-timed stamps (an i2c-polled device): every time step differs by up to
// ±50 µs, so the filters' coefficients are recomputed on every sample.
void BM_DeviceUpdateDualChipRawJitter(benchmark::State& st) {
  DeviceCalibration cal;
  cal.thermal.enabled = true;
  cal.bias_valid = true;
  DeviceEstimator est(DeviceEstimatorConfig{}, cal);
  auto log = make_log(4096);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int64_t> jitter(-50'000, 50'000);
  for (auto& s : log) s.stamp_ns += jitter(rng);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(est.update(log[i], SampleUnits::kRaw));
    if (++i == log.size()) {
      i = 0;
      for (auto& s : log) s.stamp_ns += 4096LL * 5'000'000LL;
    }
  }
  benchmark::DoNotOptimize(est.state().sensor_to_world.coeffs());
}
BENCHMARK(BM_DeviceUpdateDualChipRawJitter)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_BodyTickUpdateBothHips(benchmark::State& st) {
  BodyEstimator body(BodyEstimatorConfig{}, {}, {true, true, true});
  std::mt19937 rng(2);
  body.begin_standing_calibration();
  std::int64_t t = 0;
  for (int k = 0; k < 1000; ++k, t += 5'000'000) {  // 5 s standing: calibrated, hips valid
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      DeviceSample s = testing::raw_dual_sample(t, Vec3(0, 0, 9.80665), Vec3::Zero(),
                                                Vec3::Zero(), Vec3::Zero(), rng);
      s.device = static_cast<DeviceId>(d);
      body.update_device(s, SampleUnits::kRaw);
    }
    body.update(t);
  }
  if (!body.state().hips[0].valid || !body.state().hips[1].valid) {
    st.SkipWithError("hips not valid after the standing calibration");
    return;
  }
  for (auto _ : st) {
    body.update(t);
    t += 5'000'000;
  }
  benchmark::DoNotOptimize(body.state().hips[0].angles.flexion_rad);
}
BENCHMARK(BM_BodyTickUpdateBothHips)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace hesa::estimation

namespace hesa::estimation {
namespace {

// The orientation filter alone (owned by the orientation engineer), to attribute the total.
void BM_OrientationFilterAlone(benchmark::State& st) {
  OrientationFilter f{OrientationFilterConfig{}};
  std::size_t k = 0;
  for (auto _ : st) {
    const double ph = 0.03 * static_cast<double>(k++ & 4095);
    f.update(Vec3(0.2 * std::sin(ph), 0.1, 2.0 * std::sin(ph)),
             Vec3(std::sin(ph), 0.5, 9.8 + std::cos(ph)), 0.005);
  }
  benchmark::DoNotOptimize(f.state().sensor_to_world.coeffs());
}
BENCHMARK(BM_OrientationFilterAlone)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace hesa::estimation

// Target: a one-hour 1 kHz static log of a dual-chip device analysed in under 10 s.
// BM_CharacteriseDevice1h: every analysis of chip 1, chip 2 and fused (18 channels of 3.6 M
// samples); BM_BuildDeviceSeries1h: raw register samples → converted and fused series.
// Reading the CSV file is `hesa analyze`'s other cost (its stderr line reports it); the whole
// command as a user runs it is timed by bench_analyze_end_to_end.sh beside this file.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/imu_characterisation.hpp"

namespace hesa::analysis {
namespace {

constexpr std::size_t kSamples = 3'600'000;  // 1 h at 1 kHz

std::vector<DeviceSample> raw_samples() {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<DeviceSample> out(kSamples);
  double b1 = 0.0, b2 = 0.0;
  for (std::size_t i = 0; i < kSamples; ++i) {
    DeviceSample& s = out[i];
    s.stamp_ns = static_cast<std::int64_t>(i) * 1'000'000;
    s.seq = static_cast<std::uint16_t>(i);
    s.has_chip2 = true;
    b1 = 0.9997 * b1 + 0.5 * g(rng);
    b2 = 0.9997 * b2 + 0.5 * g(rng);
    for (std::size_t a = 0; a < 3; ++a) {
      s.chip1.accel[a] = std::round((a == 2 ? 8192.0 : 0.0) + 20.0 * g(rng) + b1);
      s.chip2.accel[a] = std::round((a == 2 ? -8192.0 : 0.0) + 20.0 * g(rng) + b2);
      s.chip1.gyro[a] = std::round(15.0 * g(rng) + b1);
      s.chip2.gyro[a] = std::round(15.0 * g(rng) + b2);
    }
    s.chip1.temperature = s.chip2.temperature = -3000.0;
  }
  return out;
}

const DeviceSeries& series() {
  static const DeviceSeries s = build_device_series(raw_samples(), SampleUnits::kRaw, {}, {});
  return s;
}

void BM_CharacteriseDevice1h(benchmark::State& state) {
  const DeviceSeries& s = series();
  for (auto _ : state) {
    DeviceCharacterisation r = characterise_device(s, {});
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] = static_cast<double>(s.samples);
}
BENCHMARK(BM_CharacteriseDevice1h)
    ->Unit(benchmark::kSecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_BuildDeviceSeries1h(benchmark::State& state) {
  const auto raw = raw_samples();
  for (auto _ : state) {
    DeviceSeries s = build_device_series(raw, SampleUnits::kRaw, {}, {});
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_BuildDeviceSeries1h)
    ->Unit(benchmark::kSecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace hesa::analysis

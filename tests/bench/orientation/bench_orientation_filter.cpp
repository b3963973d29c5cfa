// OrientationFilter::update() cost per call (the whole per-device update has a 300 ns
// median budget; this is the orientation share). Inputs cycle through a precomputed movement so
// the branches (rest/no rest, trust) are exercised as in use.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>

#include "common/units.hpp"
#include "estimation/orientation_filter.hpp"

namespace {

using hesa::Vec3;
using hesa::estimation::OrientationFilter;
using hesa::estimation::OrientationFilterConfig;

constexpr std::size_t kInputs = 4096;

struct Inputs {
  std::array<Vec3, kInputs> gyro;
  std::array<Vec3, kInputs> accel;
};

Inputs make_inputs(bool moving) {
  Inputs in;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < kInputs; ++i) {
    const double t = static_cast<double>(i) * 0.002;
    const double w = moving ? 3.0 * std::sin(6.0 * t) : 0.0;
    in.gyro[i] = Vec3(w, 0.3 * w, 0.01) + 0.004 * Vec3(noise(rng), noise(rng), noise(rng));
    in.accel[i] = Vec3(2.0 * w, 0.5, hesa::kStandardGravity_m_s2) +
                  0.19 * Vec3(noise(rng), noise(rng), noise(rng));
  }
  return in;
}

void run(benchmark::State& state, bool moving, bool jitter) {
  const Inputs in = make_inputs(moving);
  OrientationFilterConfig config;
  config.nominal_time_step_s = 0.002;
  OrientationFilter filter(config);
  std::size_t i = 0;
  for (auto _ : state) {
    const double dt = jitter ? 0.002 + 1e-6 * static_cast<double>(i & 7) : 0.002;
    filter.update(in.gyro[i], in.accel[i], dt);
    benchmark::DoNotOptimize(filter.state().sensor_to_world);
    i = (i + 1) & (kInputs - 1);
  }
}

void BM_OrientationUpdateMoving(benchmark::State& state) { run(state, true, false); }
void BM_OrientationUpdateAtRest(benchmark::State& state) { run(state, false, false); }
// Every sample a different dt: the coefficients are recomputed on each call (worst case).
void BM_OrientationUpdateJitteredDt(benchmark::State& state) { run(state, true, true); }

BENCHMARK(BM_OrientationUpdateMoving)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_OrientationUpdateAtRest)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_OrientationUpdateJitteredDt)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

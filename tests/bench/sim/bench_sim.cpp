// Generation speed of the synthetic yIMU generator: one tick = the wearer step plus three
// dual-chip device samples. Items = device samples.
#include <benchmark/benchmark.h>

#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace hesa::sim {
namespace {

void BM_GeneratorTick(benchmark::State& state, const char* preset) {
  Generator gen(GeneratorConfig{}, *preset_scenario(preset), 1);
  std::size_t samples = 0;
  for (auto _ : state) {
    const TickSamples& t = gen.step();
    samples += t.count;
    benchmark::DoNotOptimize(t.samples[0].chip1.gyro[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}
BENCHMARK_CAPTURE(BM_GeneratorTick, walk_10min, "walk_10min");
BENCHMARK_CAPTURE(BM_GeneratorTick, static_1h, "static_1h");

void BM_WearerStep(benchmark::State& state) {
  Wearer w(WearerConfig{}, 1);
  const Scenario s = *preset_scenario("walk_10min");
  double t = 20.0;
  for (auto _ : state) {
    w.step(0.002, command_at(s, t));
    t += 0.002;
    benchmark::DoNotOptimize(w.truth().segments[1].specific_force_m_s2.x());
  }
}
BENCHMARK(BM_WearerStep);

void BM_DeviceSample(benchmark::State& state) {
  DeviceSensor sensor(SensorModelConfig{}, DeviceId::kThighLeft, 500.0, 1);
  SegmentTruth truth;
  truth.specific_force_m_s2 = Vec3(0.5, 9.8, 0.1);
  truth.angular_velocity_rad_s = Vec3(0.1, 0.2, 2.0);
  DeviceSample out;
  std::int64_t stamp = 0;
  for (auto _ : state) {
    sensor.sample(truth, 1.0, stamp, out);
    stamp += 2'000'000;
    benchmark::DoNotOptimize(out.chip2.gyro[2]);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DeviceSample);

}  // namespace
}  // namespace hesa::sim

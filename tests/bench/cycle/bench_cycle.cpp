// Cost of Cycle::step for three dual-chip devices and two legs at 500 Hz, walking with
// assistance (the generator's samples are prepared outside the timed region).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "apps/support/setup.hpp"
#include "controller/cycle.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace {

using namespace hesa;

void BM_CycleStep(benchmark::State& state) {
  const HesaConfig config = load_hesa_config(std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml");
  const auto cc = make_cycle_config(config, SampleUnits::kRaw, std::nullopt);
  auto cycle = std::make_unique<controller::Cycle>(cc);
  sim::GeneratorConfig gc;
  gc.rate_hz = static_cast<double>(config.control.rate_hz);
  sim::Generator gen(gc, *sim::preset_scenario("default_30s"), 5);
  // Pre-generate the 30 s scenario's inputs.
  std::vector<TickInput> inputs;
  inputs.reserve(15000);
  while (!gen.done()) {
    const auto& s = gen.step();
    TickInput in;
    in.stamp_ns = gen.stamp_ns();
    for (std::size_t i = 0; i < s.count; ++i) {
      auto& b = in.devices[index(s.samples[i].device)];
      b.samples[b.count++] = s.samples[i];
    }
    in.op.link_alive = true;
    for (auto& a : in.actuators) {
      a.present = true;
      a.fresh = true;
      a.stamp_ns = in.stamp_ns;
      a.enabled = true;
      a.temperature_c = 30.0;
    }
    inputs.push_back(in);
  }
  auto out = std::make_unique<TickOutput>();
  std::size_t k = 0;
  bool seen_standby = false;
  for (auto _ : state) {
    TickInput& in = inputs[k];
    in.op.assist = seen_standby;
    cycle->step(in, *out);
    seen_standby = seen_standby || out->mode == Mode::kStandby;
    benchmark::DoNotOptimize(out->legs[0].torque_command_nm);
    if (++k == inputs.size()) {
      state.PauseTiming();
      k = 0;
      cycle = std::make_unique<controller::Cycle>(cc);
      seen_standby = false;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_CycleStep)->MinTime(3.0);

}  // namespace

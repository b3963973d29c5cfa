// Cost of one Supervisor::step: three yIMUs with one sample each, two drives, in assist
// (the path with the most work: every monitor, both limiters, the ramp and the events).
#include <benchmark/benchmark.h>

#include "tests/unit/safety/harness.hpp"

namespace {

void BM_SupervisorStepAssist(benchmark::State& state) {
  hesa::safety::testing::Harness h;
  if (!h.to_full_assist()) {
    state.SkipWithError("could not reach assist");
    return;
  }
  int i = 0;
  for (auto _ : state) {
    h.legs[0].torque_desired_nm = 5.0 + 0.001 * (i++ % 1000);
    h.step();
    benchmark::DoNotOptimize(h.out.torque_command_nm);
  }
  if (h.out.mode != hesa::Mode::kAssist) state.SkipWithError("left assist");
}
BENCHMARK(BM_SupervisorStepAssist)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

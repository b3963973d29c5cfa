// Cost of the gait phase estimator and the assist strategy per leg and tick (issue 4 target:
// ≤ 200 ns per leg), on a synthetic 0.9 Hz hip trajectory sampled at 500 Hz.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "common/units.hpp"
#include "controller/assist_strategy.hpp"
#include "estimation/gait_phase.hpp"

namespace {

using namespace hesa;

struct Sample {
  double q, v;
};

std::vector<Sample> trajectory() {
  std::vector<Sample> s;
  const double dt = 0.002;
  double phase = 0.0;
  for (int i = 0; i < 30000; ++i) {
    const double w = 2.0 * kPi * phase;
    s.push_back({deg_to_rad(8.0 + 22.0 * std::cos(w - 5.65) + 4.0 * std::cos(2.0 * w - 1.2)),
                 deg_to_rad(-0.9 * 2.0 * kPi *
                            (22.0 * std::sin(w - 5.65) + 8.0 * std::sin(2.0 * w - 1.2)))});
    phase += 0.9 * dt;
    phase -= std::floor(phase);
  }
  return s;
}

void run(benchmark::State& state, estimation::PhaseMethod method) {
  const auto traj = trajectory();
  estimation::GaitPhaseConfig gc;
  gc.method = static_cast<std::size_t>(method);
  estimation::GaitPhaseEstimator est(gc);
  controller::AssistConfig ac;
  ac.strategy = static_cast<std::size_t>(controller::StrategyKind::kHesaPhase);
  controller::AssistController assist(ac, 75.0, 0.002);
  std::array<controller::LegAssistInput, kSideCount> legs{};
  std::array<double, kSideCount> torque{};
  std::size_t k = 0;
  for (auto _ : state) {
    const Sample& s = traj[k];
    const auto& out = est.update(s.q, s.v, 0.002);
    for (auto& l : legs) {
      l.present = true;
      l.angles_valid = true;
      l.hip_flexion_rad = s.q;
      l.phase_valid = out.valid;
      l.gait_phase = out.phase;
      l.phase_confidence = out.confidence;
      l.walking = out.walking;
    }
    assist.step(legs, true, torque);  // both legs' strategy: counted as two legs below
    benchmark::DoNotOptimize(torque[0]);
    if (++k == traj.size()) k = 0;
  }
  state.counters["legs"] = 1;
}

void BM_PhasePortraitPlusStrategy(benchmark::State& s) {
  run(s, estimation::PhaseMethod::kPhasePortrait);
}
void BM_AdaptiveOscillatorPlusStrategy(benchmark::State& s) {
  run(s, estimation::PhaseMethod::kAdaptiveOscillator);
}
BENCHMARK(BM_PhasePortraitPlusStrategy);
BENCHMARK(BM_AdaptiveOscillatorPlusStrategy);

}  // namespace

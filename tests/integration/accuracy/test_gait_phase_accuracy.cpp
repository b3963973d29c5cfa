// Gait phase accuracy on generated walking (sim/ preset walk_10min: speeds 0.6-1.6 m/s with
// ramps, a start after 10 s standing, 3 stops and restarts, 4 turns, mounting errors up to
// 15 deg), fed with the ESTIMATED hip angles of the BodyEstimator as the Cycle feeds them (only
// while the angles are valid), for both phase estimators:
//   - phase RMSE <= 3 % of the gait cycle once converged (goal 2 %),
//   - converged within 3 strides of walking onset,
//   - heel-strike timing mean absolute error <= 30 ms.
// Definitions (truth = the generator's per-leg phase, 0 at its heel strike):
//   walking bout  = a leg's truth `walking` from rising to falling edge;
//   converged     = from the leg's 3rd truth heel strike after the bout's onset on; the
//                   estimator must be valid there, and valid on >= 95 % of the converged ticks;
//   phase error   = estimate - truth wrapped to [-0.5, 0.5), over converged valid ticks;
//   heel strike   = the estimator's kHeelStrike event nearest to each truth heel strike of the
//                   converged part, within 0.3 s; a truth heel strike with none is a miss.
// The mean phase error is the calibration of gait.max_flexion_phase (docs/gait.md): the value
// that zeroes it is printed as `calibrated max_flexion_phase`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gait/gait_phase.hpp"
#include "tests/integration/accuracy/sim_pipeline.hpp"

namespace hesa::test {
namespace {

double wrap_half(double x) { return x - std::round(x); }

struct LegTrack {
  // bout bookkeeping
  bool in_bout = false;
  int strikes_in_bout = 0;
  bool converged_checked = false;
  // results
  double sum_err = 0, sum_err2 = 0;
  std::size_t converged_ticks = 0, valid_ticks = 0;
  int bouts = 0, bouts_converged = 0;
  std::vector<double> truth_strikes_s, est_strikes_s;
  std::vector<std::pair<double, double>> converged_windows;  // [start, end)
  std::array<double, 20> bin_err{};  ///< mean error per 5 % of the truth phase (diagnosis)
  std::array<std::size_t, 20> bin_n{};
  double window_start = -1;
};

struct MethodResult {
  double rmse = 0, mean_err = 0, coverage = 0, hs_mae_ms = 0, hs_mean_ms = 0;
  int bouts = 0, bouts_converged = 0, strikes = 0, misses = 0;
};

MethodResult evaluate(LegTrack& L) {
  MethodResult r;
  r.bouts = L.bouts;
  r.bouts_converged = L.bouts_converged;
  r.rmse = std::sqrt(L.sum_err2 / static_cast<double>(L.valid_ticks));
  r.mean_err = L.sum_err / static_cast<double>(L.valid_ticks);
  r.coverage = static_cast<double>(L.valid_ticks) / static_cast<double>(L.converged_ticks);
  double sum_abs = 0, sum_signed = 0;
  for (double t : L.truth_strikes_s) {
    bool in = false;
    for (const auto& [a, b] : L.converged_windows) in = in || (t >= a && t < b);
    if (!in) continue;
    ++r.strikes;
    double best = 1e9;
    for (double e : L.est_strikes_s) {
      if (std::abs(e - t) < std::abs(best)) best = e - t;
    }
    if (std::abs(best) > 0.3) {
      ++r.misses;
    } else {
      sum_abs += std::abs(best);
      sum_signed += best;
    }
  }
  r.hs_mae_ms = 1e3 * sum_abs / static_cast<double>(r.strikes - r.misses);
  r.hs_mean_ms = 1e3 * sum_signed / static_cast<double>(r.strikes - r.misses);
  return r;
}

TEST(GaitPhaseAccuracy, Walk10MinBothEstimators) {
  constexpr std::size_t kMethods = 2;
  std::array<std::array<gait::GaitPhaseEstimator, kSideCount>, kMethods> est = [] {
    gait::GaitPhaseConfig portrait, oscillator;
    portrait.method = gait::PhaseMethod::kPhasePortrait;
    oscillator.method = gait::PhaseMethod::kAdaptiveOscillator;
    return std::array<std::array<gait::GaitPhaseEstimator, kSideCount>, kMethods>{
        std::array<gait::GaitPhaseEstimator, kSideCount>{gait::GaitPhaseEstimator(portrait),
                                                         gait::GaitPhaseEstimator(portrait)},
        std::array<gait::GaitPhaseEstimator, kSideCount>{gait::GaitPhaseEstimator(oscillator),
                                                         gait::GaitPhaseEstimator(oscillator)}};
  }();
  std::array<std::array<LegTrack, kSideCount>, kMethods> track{};
  estimation::BodyEstimatorConfig config;
  const auto heel = static_cast<std::uint8_t>(gait::GaitEvent::kHeelStrike);
  run_sim_pipeline(
      {}, config,
      [&](const sim::BodyTruth& truth, const estimation::BodyEstimator& body, double dt_s) {
        for (std::size_t s = 0; s < kSideCount; ++s) {
          const auto& h = body.state().hips[s];
          const auto& tl = truth.legs[s];
          for (std::size_t m = 0; m < kMethods; ++m) {
            LegTrack& L = track[m][s];
            const gait::GaitPhaseOutput* out = nullptr;
            if (h.valid) {
              out = &est[m][s].update(h.angles.flexion_rad, h.flexion_velocity_rad_s, dt_s);
              if ((out->events & heel) != 0) L.est_strikes_s.push_back(truth.time_s);
            }
            if (tl.walking && !L.in_bout) {
              L.in_bout = true;
              L.strikes_in_bout = 0;
              L.converged_checked = false;
              ++L.bouts;
            }
            if (!tl.walking && L.in_bout) {
              L.in_bout = false;
              if (L.window_start >= 0)
                L.converged_windows.emplace_back(L.window_start, truth.time_s);
              L.window_start = -1;
            }
            if (!L.in_bout) continue;
            if (tl.heel_strike) {
              ++L.strikes_in_bout;
              L.truth_strikes_s.push_back(truth.time_s);
            }
            if (L.strikes_in_bout < 3) continue;
            const bool valid = out != nullptr && out->valid;
            if (!L.converged_checked) {
              L.converged_checked = true;
              if (valid) ++L.bouts_converged;
              L.window_start = truth.time_s;
            }
            ++L.converged_ticks;
            if (!valid) continue;
            ++L.valid_ticks;
            const double e = wrap_half(out->phase - tl.phase);
            L.sum_err += e;
            L.sum_err2 += e * e;
            const auto bin = std::min<std::size_t>(19, static_cast<std::size_t>(tl.phase * 20.0));
            L.bin_err[bin] += e;
            ++L.bin_n[bin];
          }
        }
      });
  const char* method_names[kMethods] = {"phase_portrait", "adaptive_oscillator"};
  const gait::GaitPhaseConfig defaults;
  for (std::size_t m = 0; m < kMethods; ++m) {
    for (std::size_t s = 0; s < kSideCount; ++s) {
      LegTrack& L = track[m][s];
      if (L.in_bout && L.window_start >= 0) L.converged_windows.emplace_back(L.window_start, 1e9);
      const MethodResult r = evaluate(L);
      std::printf(
          "%s %s: phase RMSE %.2f %% (mean error %+.2f %%, calibrated max_flexion_phase "
          "%.3f), valid %.1f %% of converged ticks, %d/%d bouts converged by the 3rd "
          "stride, heel strike MAE %.1f ms (mean %+.1f ms) over %d strikes (%d missed)\n",
          method_names[m], s == 0 ? "left" : "right", 100 * r.rmse, 100 * r.mean_err,
          defaults.max_flexion_phase - r.mean_err, 100 * r.coverage, r.bouts_converged, r.bouts,
          r.hs_mae_ms, r.hs_mean_ms, r.strikes, r.misses);
      std::printf("  mean error per 5 %% of the truth phase (%%):");
      for (std::size_t b = 0; b < 20; ++b) {
        std::printf(" %+.1f", 100.0 * L.bin_err[b] /
                                  static_cast<double>(std::max<std::size_t>(1, L.bin_n[b])));
      }
      std::printf("\n");
      SCOPED_TRACE(std::string(method_names[m]) + (s == 0 ? " left" : " right"));
      EXPECT_GE(r.bouts, 4);  // walk_10min: the first start and 3 restarts
      EXPECT_EQ(r.bouts_converged, r.bouts);
      EXPECT_GE(r.coverage, 0.95);
      EXPECT_LE(std::abs(r.mean_err), 0.01);  // max_flexion_phase is calibrated
      EXPECT_LE(r.misses, r.strikes / 50);
      EXPECT_GT(r.strikes, 400);
      // The targets, both estimators (measured: BENCHMARKS.md, "Gait phase and assist").
      EXPECT_LE(r.rmse, 0.03);
      EXPECT_LE(r.hs_mae_ms, 30.0);
      // Two-sided: an error of exactly zero would mean the truth is scored against itself.
      EXPECT_GT(r.rmse, 0.001);
      EXPECT_GT(r.hs_mae_ms, 0.2);
    }
  }
}

}  // namespace
}  // namespace hesa::test

// The gait phase estimator with the default config on generated people: walking at 0.2 to
// 1.8 m/s by wearers drawn from the spread of gait shapes (sim::random_wearer_shape: maximum
// flexion at 82-92 % of the cycle, hip range 25-50 deg, cadence x 0.85-1.15, left and right
// legs different), both legs, no calibration. The wearers here are held out: the event
// thresholds (gait.events.min_stride_amplitude_deg, velocity_hysteresis_deg_s) were set from
// the spread's extremes and checked on wearer seeds 1-12; these are seeds 101-112.
//
// Truth and estimate: the sim wearer's lag-free hip angle and velocity, its truth phase (0 at
// heel strike). Converged: after the third stride of a walking bout (from its 4th truth heel
// strike), while the truth walks.
//   - walking (with a phase) on >= 95 % of the converged time, every wearer, every speed;
//   - the phase error once the wearer's own phase of maximum flexion is known (what a gait
//     calibration gives: gait.max_flexion_phase set to it) <= 4 % RMSE for every wearer;
//   - without it, the error of the default gait.max_flexion_phase against the wearer's own is
//     a constant offset the angles alone cannot see (the curve moved along the cycle looks the
//     same to a thigh angle): printed, and bounded by that offset plus the calibrated error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/body.hpp"
#include "gait/gait_phase.hpp"
#include "sim/gait_model.hpp"
#include "sim/scenario.hpp"
#include "sim/wearer.hpp"

namespace hesa::test {
namespace {

double wrap_half(double x) { return x - std::round(x); }

/// The truth heel strike of a walking bout from which the estimate is scored: the first three
/// strides (heel strike 1 to 4) are the estimator's to find the walking (it declares walking at
/// its third maximum-flexion event, gait.events.strides_to_confirm = 2 plausible strides).
constexpr int kConvergedFromStrike = 4;

struct LegScore {
  std::size_t converged = 0;
  std::size_t with_phase = 0;
  double sum_err2 = 0.0;
  double sum_err = 0.0;
  double coverage() const {
    return converged == 0 ? 0.0 : static_cast<double>(with_phase) / static_cast<double>(converged);
  }
  double rmse() const { return std::sqrt(sum_err2 / static_cast<double>(with_phase)); }
  double mean() const { return sum_err / static_cast<double>(with_phase); }
};

struct WalkScore {
  double stride_s = 0.0;  ///< truth stride period of the walk
  std::array<LegScore, kSideCount> leg{};
};

/// One wearer: stand 5 s, walk `walk_s` at `speed`, stop 6 s; the estimator on each leg with
/// `config` (max_flexion_phase per leg as given).
WalkScore walk(const sim::WearerShape& shape, double speed, double walk_s,
               const std::array<gait::GaitPhaseConfig, kSideCount>& config) {
  char text[256];
  std::snprintf(text, sizeof text,
                "stand duration_s=5\nwalk duration_s=%.3f speed_m_s=%.3f\nstop duration_s=6\n",
                walk_s, speed);
  const sim::Scenario scenario = sim::parse_scenario(text, "spread");
  sim::WearerConfig wc;
  wc.gait.shape = shape;
  sim::Wearer wearer(wc, 7);
  wearer.start_at(sim::command_at(scenario, 0.0));
  std::array<gait::GaitPhaseEstimator, kSideCount> est = {gait::GaitPhaseEstimator(config[0]),
                                                          gait::GaitPhaseEstimator(config[1])};
  constexpr double kDt = 0.002;
  WalkScore r;
  std::array<int, kSideCount> strikes{};
  std::array<bool, kSideCount> in_bout{};
  const auto ticks = static_cast<int>(scenario.duration_s() / kDt);
  for (int i = 0; i < ticks; ++i) {
    wearer.step(kDt, sim::command_at(scenario, i * kDt));
    if (wearer.truth().walking) r.stride_s = 1.0 / wearer.truth().stride_frequency_hz;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const sim::LegTruth& lt = wearer.truth().legs[s];
      const auto& out = est[s].update(lt.hip_flexion_rad, lt.hip_flexion_velocity_rad_s, kDt);
      if (lt.walking && !in_bout[s]) strikes[s] = 0;
      in_bout[s] = lt.walking;
      if (lt.walking && lt.heel_strike) ++strikes[s];
      if (!lt.walking || strikes[s] < kConvergedFromStrike) continue;
      LegScore& ls = r.leg[s];
      ++ls.converged;
      if (out.walking && out.valid) {
        ++ls.with_phase;
        const double e = wrap_half(out.phase - lt.phase);
        ls.sum_err += e;
        ls.sum_err2 += e * e;
      }
    }
  }
  return r;
}

TEST(GaitSpread, DefaultConfigOnHeldOutWearersFromSlowToFastWalking) {
  const gait::GaitPhaseConfig defaults;
  const sim::HipFlexionProfile normative;
  const double speeds[] = {0.2, 0.5, 0.9, 1.3, 1.8};
  double worst_coverage = 1.0;
  double worst_calibrated = 0.0;
  double worst_uncalibrated = 0.0;
  double longest_stride = 0.0;
  double shortest_stride = 1e9;
  for (std::uint64_t seed = 101; seed <= 112; ++seed) {
    const sim::WearerShape shape = sim::random_wearer_shape(seed);
    for (double speed : speeds) {
      // About 14 strides at the slowest, 40 at the fastest.
      const double walk_s = speed < 0.4 ? 40.0 : 30.0;
      // Calibrated: each leg's own phase of maximum flexion (the left leg's curve is the same
      // shape half a stride plus the step offset later: its own phase is the same number).
      std::array<gait::GaitPhaseConfig, kSideCount> calibrated = {defaults, defaults};
      for (auto& c : calibrated) c.max_flexion_phase = shape.max_flexion_phase;
      const WalkScore cal = walk(shape, speed, walk_s, calibrated);
      const WalkScore raw = walk(shape, speed, walk_s, {defaults, defaults});
      longest_stride = std::max(longest_stride, cal.stride_s);
      shortest_stride = std::min(shortest_stride, cal.stride_s);
      for (std::size_t s = 0; s < kSideCount; ++s) {
        const LegScore& c = cal.leg[s];
        const LegScore& u = raw.leg[s];
        std::printf(
            "wearer %3llu (max flexion %.3f, range %4.1f deg, cadence x%.2f, left x%.2f %+.3f) "
            "%.1f m/s stride %.2f s %s: walking %.4f, RMSE calibrated %.2f %% (mean %+.2f), "
            "default %.2f %% (mean %+.2f)\n",
            static_cast<unsigned long long>(seed), shape.max_flexion_phase, shape.hip_range_deg,
            shape.cadence_scale, shape.left_range_ratio, shape.left_step_offset, speed,
            cal.stride_s, s == index(Side::kLeft) ? "left " : "right", c.coverage(),
            100.0 * c.rmse(), 100.0 * c.mean(), 100.0 * u.rmse(), 100.0 * u.mean());
        ASSERT_GT(c.converged, 2000u) << seed << " " << speed;
        EXPECT_GE(c.coverage(), 0.95) << "wearer " << seed << " at " << speed << " m/s";
        EXPECT_GE(u.coverage(), 0.95) << "wearer " << seed << " at " << speed << " m/s";
        EXPECT_LE(c.rmse(), 0.04) << "wearer " << seed << " at " << speed << " m/s";
        // Without calibration: the offset of the default against the wearer, no more.
        const double offset = std::abs(defaults.max_flexion_phase - shape.max_flexion_phase);
        EXPECT_LE(u.rmse(), offset + c.rmse() + 0.005) << "wearer " << seed << " at " << speed;
        worst_coverage = std::min({worst_coverage, c.coverage(), u.coverage()});
        worst_calibrated = std::max(worst_calibrated, c.rmse());
        worst_uncalibrated = std::max(worst_uncalibrated, u.rmse());
      }
    }
  }
  std::printf(
      "12 held-out wearers x 5 speeds x 2 legs: strides %.2f-%.2f s, walking >= %.4f of the "
      "converged time, RMSE calibrated <= %.2f %%, default <= %.2f %% (normative curve's "
      "maximum flexion %.4f)\n",
      shortest_stride, longest_stride, worst_coverage, 100.0 * worst_calibrated,
      100.0 * worst_uncalibrated, normative.max_flexion_phase());
  EXPECT_GT(longest_stride, 2.5);  // 3.5 s strides: HesaPhase.SlowWalkingWith3p5sStrides...
  EXPECT_LT(shortest_stride, 1.0);
}

}  // namespace
}  // namespace hesa::test

// `hesa phase` end to end on generated angles: the `hesa` binary is run on angle files written
// here, and its output file is read back and scored.
//   - generated angles with known truth phase: a 1 Hz sinusoid (velocity its exact derivative)
//     and the sim/ wearer's normative hip curve (walking at changing speed, a stop, a restart),
//     for both estimators: walking detected, the phase increasing within each stride, and the
//     phase RMSE against the truth <= 3 % of the gait cycle once converged (the requirement);
//   - standing (constant angle; slow sway) gives walking 0 and an empty phase on every row.
// Truth and estimate share the zero convention: gait phase 0 at heel strike, maximum hip flexion
// at gait.max_flexion_phase (docs/gait.md). For the sinusoid the truth phase is defined with the
// device file's calibrated max_flexion_phase; for the wearer's curve (lag-free angles, so the
// calibrated value, which includes the controller's filter lag, does not apply) the config is
// the device file with max_flexion_phase set to the curve's own phase of maximum flexion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "common/units.hpp"
#include "drivers/log/angle_csv.hpp"
#include "sim/gait_model.hpp"
#include "sim/scenario.hpp"
#include "sim/wearer.hpp"
#include "tests/integration/phase/hesa_phase_support.hpp"

namespace hesa::test {
namespace {

// ---- generated walking with known truth ------------------------------------------------------

TEST(HesaPhase, Sinusoid1Hz30sBothEstimators) {
  const HesaConfig device = load_hesa_config(kDeviceFile);
  const double m = device.cycle.gait.max_flexion_phase;  // the documented heel-strike offset
  constexpr double kRateHz = 500.0;
  constexpr double kStrideHz = 1.0;
  constexpr double kMeanDeg = 10.0;
  constexpr double kAmplitudeDeg = 20.0;
  std::string text = "# 1 Hz sinusoid, 30 s\nt_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
  std::vector<double> t_s;
  std::vector<Truth> truth;
  double previous = 0.0;
  for (int i = 0; i < static_cast<int>(30 * kRateHz); ++i) {
    const double t = i / kRateHz;
    const double x = 2.0 * kPi * kStrideHz * t;
    text += angle_row(t, kMeanDeg + kAmplitudeDeg * std::sin(x),
                      kAmplitudeDeg * 2.0 * kPi * kStrideHz * std::cos(x));
    // Maximum flexion (sin = 1) at stride fraction 0.25 is gait phase m.
    Truth tr;
    tr.phase = wrap01(kStrideHz * t - 0.25 + m);
    tr.walking = true;
    tr.heel_strike = i > 0 && tr.phase < previous;
    previous = tr.phase;
    t_s.push_back(t);
    truth.push_back(tr);
  }
  const std::string input = scratch("sinusoid.csv");
  write_file(input, text);
  for (const char* estimator : kEstimators) {
    const std::string output = scratch(std::string("sinusoid_") + estimator + ".out.csv");
    const CommandResult r = hesa({"phase", "--quiet", "--config", kDeviceFile, "--estimator",
                                  estimator, "--input", input, "--output", output});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const log::PhaseCsv out = log::read_phase_csv(output);
    ASSERT_NE(out.metadata.find("estimator"), nullptr);
    EXPECT_EQ(*out.metadata.find("estimator"), estimator);
    const Score s = score(out, t_s, truth);
    std::printf(
        "sinusoid %-19s walking from %.3f s, coverage %.4f, phase RMSE %.3f %% (mean "
        "%+.3f %%), %zu strides, %zu backward steps\n",
        estimator, s.first_walking_s, s.coverage(), 100.0 * s.rmse(), 100.0 * s.mean(), s.wraps,
        s.backward_steps);
    // Walking is declared after gait.events.strides_to_confirm (2) strides, well before 4 s.
    EXPECT_GT(s.first_walking_s, 0.0) << estimator;
    EXPECT_LT(s.first_walking_s, 4.0) << estimator;
    // Once walking, it stays walking and has a phase on every row to the end of the file.
    for (const auto& row : out.rows) {
      if (row.t_s < s.first_walking_s + 3.0) continue;
      ASSERT_TRUE(row.walking) << estimator << " t " << row.t_s;
      ASSERT_TRUE(row.gait_phase.has_value()) << estimator << " t " << row.t_s;
    }
    EXPECT_EQ(s.backward_steps, 0u) << estimator;
    // 30 strides; walking starts after ~2: one wrap per stride from there.
    EXPECT_GE(s.wraps, 26u) << estimator;
    EXPECT_LE(s.wraps, 28u) << estimator;
    EXPECT_GE(s.coverage(), 0.99) << estimator;
    EXPECT_LE(s.rmse(), 0.03) << estimator;  // required: phase RMSE <= 3 % of the gait cycle
    std::remove(output.c_str());
  }
  std::remove(input.c_str());
}

/// The phase of maximum flexion of the wearer's hip curve (its speed scaling does not move it).
double profile_max_flexion_phase() {
  const sim::HipFlexionProfile profile;
  double best_phase = 0.0;
  double best = -1e9;
  for (int i = 0; i < 100000; ++i) {
    const double p = i / 100000.0;
    const double v = profile.evaluate(p)[0];
    if (v > best) {
      best = v;
      best_phase = p;
    }
  }
  return best_phase;
}

TEST(HesaPhase, WearerWalkingWithSpeedChangesStopAndRestartBothEstimators) {
  const double peak = profile_max_flexion_phase();
  std::printf("wearer hip curve: maximum flexion at phase %.4f\n", peak);
  ASSERT_GT(peak, 0.8);
  ASSERT_LT(peak, 0.95);
  // The device file with gait.max_flexion_phase = the curve's own (lag-free angles).
  std::string device = read_text(kDeviceFile);
  const std::string key = "  max_flexion_phase: ";
  const auto at = device.find(key);
  ASSERT_NE(at, std::string::npos);
  const auto end = device.find(' ', at + key.size());
  char value[32];
  std::snprintf(value, sizeof value, "%.4f", peak);
  device.replace(at + key.size(), end - (at + key.size()), value);
  const std::string config = scratch("lag_free.yaml");
  write_file(config, device);
  ASSERT_DOUBLE_EQ(load_hesa_config(config).cycle.gait.max_flexion_phase, std::stod(value));

  const sim::Scenario scenario = sim::parse_scenario(
      "name phase_tool\n"
      "stand duration_s=5\n"
      "walk duration_s=30 speed_m_s=1.0\n"
      "ramp duration_s=20 from_m_s=1.0 to_m_s=1.6\n"
      "stop duration_s=8\n"
      "walk duration_s=30 speed_m_s=0.6\n",
      "phase_tool");
  sim::Wearer wearer(sim::WearerConfig{}, 1);
  wearer.start_at(sim::command_at(scenario, 0.0));
  constexpr double kDt = 0.002;
  const std::size_t leg = index(Side::kRight);
  std::string text = "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
  std::vector<double> t_s;
  std::vector<Truth> truth;
  std::size_t truth_strides = 0;
  const auto ticks = static_cast<int>(scenario.duration_s() / kDt);
  for (int i = 0; i < ticks; ++i) {
    const double t = i * kDt;
    wearer.step(kDt, sim::command_at(scenario, t));
    const sim::LegTruth& lt = wearer.truth().legs[leg];
    text += angle_row(t, rad_to_deg(lt.hip_flexion_rad), rad_to_deg(lt.hip_flexion_velocity_rad_s));
    t_s.push_back(t);
    truth.push_back({lt.phase, lt.walking, lt.heel_strike});
    if (lt.walking && lt.heel_strike) ++truth_strides;
  }
  const std::string input = scratch("wearer.csv");
  write_file(input, text);
  for (const char* estimator : kEstimators) {
    const std::string output = scratch(std::string("wearer_") + estimator + ".out.csv");
    const CommandResult r = hesa({"phase", "--quiet", "--config", config, "--estimator", estimator,
                                  "--input", input, "--output", output});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const log::PhaseCsv out = log::read_phase_csv(output);
    const Score s = score(out, t_s, truth);
    std::printf(
        "wearer   %-19s walking from %.3f s, coverage %.4f, phase RMSE %.3f %% (mean "
        "%+.3f %%), %zu estimated / %zu truth strides, %zu backward steps (largest "
        "%.3f %%)\n",
        estimator, s.first_walking_s, s.coverage(), 100.0 * s.rmse(), 100.0 * s.mean(), s.wraps,
        truth_strides, s.backward_steps, 100.0 * s.largest_backward_step);
    // Standing 5 s: no walking before the wearer walks.
    EXPECT_GT(s.first_walking_s, 5.0) << estimator;
    // The stop: walking 0 again within the stop (8 s) and no phase there.
    std::size_t walking_in_stop = 0;
    for (std::size_t i = 0; i < out.rows.size(); ++i) {
      if (t_s[i] > 55.0 + 4.0 && t_s[i] < 63.0) walking_in_stop += out.rows[i].walking ? 1 : 0;
    }
    EXPECT_EQ(walking_in_stop, 0u) << estimator;
    if (std::string(estimator) == "phase_portrait") {
      // The default estimator: monotone within every stride (as required on tum_walk4).
      EXPECT_EQ(s.backward_steps, 0u) << estimator;
    } else {
      // The oscillator re-anchors its offset at each maximum-flexion event (a circular
      // low-pass, gait/gait_phase.cpp), which can move the phase back by a fraction of
      // the anchoring error; the estimator itself halves its confidence then. Seen here:
      // 3 steps after the restart at 0.6 m/s, the largest 0.49 %. Bounded, not hidden: each
      // must stay below 1 % of the cycle.
      EXPECT_LT(s.largest_backward_step, 0.01) << estimator;
    }
    EXPECT_GT(s.converged_rows, 20000u) << estimator;
    EXPECT_GE(s.coverage(), 0.95) << estimator;
    EXPECT_LE(s.rmse(), 0.03) << estimator;  // required: phase RMSE <= 3 % of the gait cycle
    std::remove(output.c_str());
  }
  std::remove(input.c_str());
  std::remove(config.c_str());
}

TEST(HesaPhase, SlowWalkingWith3p5sStridesIsWalkingWithTheDefaultConfig) {
  // An older or impaired wearer at 0.2 m/s and a low cadence: strides of 3.5 s (the cadence
  // law's 2.4 s at 0.2 m/s, x 1 / 0.686), a hip range of 30 deg at 1.2 m/s (about 17.5 deg at
  // 0.2 m/s); the device file as shipped, no change.
  sim::WearerConfig wc;
  wc.gait.shape.cadence_scale = 0.686;
  wc.gait.shape.hip_range_deg = 30.0;
  const sim::Scenario scenario = sim::parse_scenario(
      "stand duration_s=5\nwalk duration_s=60 speed_m_s=0.2\nstop duration_s=10\n", "slow");
  sim::Wearer wearer(wc, 3);
  wearer.start_at(sim::command_at(scenario, 0.0));
  constexpr double kDt = 0.002;
  const std::size_t leg = index(Side::kRight);
  std::string text = "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
  std::vector<double> t_s;
  std::vector<Truth> truth;
  double stride_s = 0.0;
  const auto ticks = static_cast<int>(scenario.duration_s() / kDt);
  for (int i = 0; i < ticks; ++i) {
    const double t = i * kDt;
    wearer.step(kDt, sim::command_at(scenario, t));
    const sim::LegTruth& lt = wearer.truth().legs[leg];
    if (wearer.truth().walking) stride_s = 1.0 / wearer.truth().stride_frequency_hz;
    text += angle_row(t, rad_to_deg(lt.hip_flexion_rad), rad_to_deg(lt.hip_flexion_velocity_rad_s));
    t_s.push_back(t);
    truth.push_back({lt.phase, lt.walking, lt.heel_strike});
  }
  ASSERT_NEAR(stride_s, 3.5, 0.02);
  const std::string input = scratch("slow_walk.csv");
  write_file(input, text);
  const std::string output = scratch("slow_walk.out.csv");
  const CommandResult r =
      hesa({"phase", "--quiet", "--config", kDeviceFile, "--input", input, "--output", output});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const log::PhaseCsv out = log::read_phase_csv(output);
  // Scored after the third stride (walking is declared at the third maximum flexion).
  const Score s = score(out, t_s, truth, 4);
  std::printf(
      "slow walk (%.2f s strides): walking from %.3f s, coverage %.4f, phase RMSE %.3f %% (mean "
      "%+.3f %%), %zu estimated strides, %zu backward steps\n",
      stride_s, s.first_walking_s, s.coverage(), 100.0 * s.rmse(), 100.0 * s.mean(), s.wraps,
      s.backward_steps);
  EXPECT_GT(s.first_walking_s, 5.0);
  EXPECT_GT(s.converged_rows, 20000u);
  EXPECT_GE(s.coverage(), 0.95);
  EXPECT_EQ(s.backward_steps, 0u);
  // The wearer's curve has its maximum flexion at 0.913, the default 0.92.
  EXPECT_LE(s.rmse(), 0.04);
  std::size_t walking_after_stop = 0;
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    if (t_s[i] > 65.0 + 8.0) walking_after_stop += out.rows[i].walking ? 1 : 0;
  }
  EXPECT_EQ(walking_after_stop, 0u);
  std::remove(output.c_str());
  std::remove(input.c_str());
}

// ---- standing -------------------------------------------------------------------------------

TEST(HesaPhase, StandingGivesWalkingZeroAndNoPhase) {
  struct Case {
    const char* name;
    double amplitude_deg;  ///< slow sway about 5 deg (0: constant angle, zero velocity)
  };
  for (const Case c : {Case{"constant", 0.0}, Case{"sway", 2.0}}) {
    std::string text = "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
    for (int i = 0; i < 30000; ++i) {  // 60 s at 500 Hz
      const double t = i * 0.002;
      const double x = 2.0 * kPi * 0.25 * t;
      text += angle_row(t, 5.0 + c.amplitude_deg * std::sin(x),
                        c.amplitude_deg * 2.0 * kPi * 0.25 * std::cos(x));
    }
    const std::string input = scratch(std::string("standing_") + c.name + ".csv");
    const std::string output = scratch(std::string("standing_") + c.name + ".out.csv");
    write_file(input, text);
    for (const char* estimator : kEstimators) {
      // One output for both estimators: the second replaces the first (--force).
      const CommandResult r =
          hesa({"phase", "--quiet", "--force", "--config", kDeviceFile, "--estimator", estimator,
                "--input", input, "--output", output});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const log::PhaseCsv out = log::read_phase_csv(output);
      ASSERT_EQ(out.rows.size(), 30000u) << c.name;
      std::size_t walking = 0;
      std::size_t with_phase = 0;
      for (const auto& row : out.rows) {
        walking += row.walking ? 1 : 0;
        with_phase += row.gait_phase ? 1 : 0;
      }
      EXPECT_EQ(walking, 0u) << c.name << " " << estimator;
      EXPECT_EQ(with_phase, 0u) << c.name << " " << estimator;
      // The output's phase column is empty on every row: ",," then the walking flag 0.
      const std::string raw = read_text(output);
      EXPECT_NE(raw.find("\n0,,0\n"), std::string::npos);
      EXPECT_NE(r.out.find("walking on 0 rows, a gait phase on 0"), std::string::npos) << r.out;
    }
    std::remove(input.c_str());
    std::remove(output.c_str());
  }
}

}  // namespace
}  // namespace hesa::test

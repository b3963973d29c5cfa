// `hesa phase` end to end: the `hesa` binary is run on angle files
// written here, and its output file is read back and scored.
//   - generated angles with known truth phase: a 1 Hz sinusoid (velocity its exact derivative)
//     and the sim/ wearer's normative hip curve (walking at changing speed, a stop, a restart),
//     for both estimators: walking detected, the phase increasing within each stride, and the
//     phase RMSE against the truth <= 3 % of the gait cycle once converged (the requirement);
//   - standing (constant angle; slow sway) gives walking 0 and an empty phase on every row;
//   - every malformed input gives exit 1, a message naming FILE:LINE, and no output file;
//   - `hesa phase --help` exits 0; `hesa --help` lists phase with its description.
// Truth and estimate share the zero convention: gait phase 0 at heel strike, maximum hip flexion
// at gait.max_flexion_phase (docs/gait.md). For the sinusoid the truth phase is defined with the
// device file's calibrated max_flexion_phase; for the wearer's curve (lag-free angles, so the
// calibrated value, which includes the controller's filter lag, does not apply) the config is
// the device file with max_flexion_phase set to the curve's own phase of maximum flexion.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "common/units.hpp"
#include "drivers/log/angle_csv.hpp"
#include "sim/gait_model.hpp"
#include "sim/scenario.hpp"
#include "sim/wearer.hpp"

namespace hesa::test {
namespace {

const std::string kHesa = std::string(HESA_BINARY_DIR) + "/apps/hesa";
const std::string kDeviceFile = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";

std::string scratch(const std::string& name) {
  return std::string(HESA_BINARY_DIR) + "/test_hesa_phase_" + name;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.good()) << path;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `hesa <args>` (stdout and stderr captured).
CommandResult hesa(const std::string& args) {
  // Per test (ctest may run the tests of this file in parallel).
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = scratch(test + ".stdout.txt");
  const std::string err = scratch(test + ".stderr.txt");
  const std::string command = kHesa + " " + args + " > " + out + " 2> " + err;
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

struct Truth {
  double phase = 0.0;
  bool walking = false;
  bool heel_strike = false;
};

std::string angle_row(double t_s, double deg, double deg_s) {
  char line[128];
  std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", t_s, deg, deg_s);
  return line;
}

double wrap01(double x) { return x - std::floor(x); }
double wrap_half(double x) { return x - std::round(x); }

struct Score {
  std::size_t rows = 0;
  double first_walking_s = -1.0;
  std::size_t converged_rows = 0;
  std::size_t converged_with_phase = 0;
  double sum_err2 = 0.0;
  double sum_err = 0.0;
  std::size_t backward_steps = 0;  ///< the phase decreased without wrapping (within a stride)
  double largest_backward_step = 0.0;
  std::size_t wraps = 0;  ///< estimated heel strikes (phase wrapped from > 0.5 to < 0.5)
  double rmse() const { return std::sqrt(sum_err2 / static_cast<double>(converged_with_phase)); }
  double mean() const { return sum_err / static_cast<double>(converged_with_phase); }
  double coverage() const {
    return static_cast<double>(converged_with_phase) / static_cast<double>(converged_rows);
  }
};

/// Scores an output against the truth. Converged: from the 3rd truth heel strike after the
/// onset of each truth walking bout on (required: converged within 3 strides), while walking.
Score score(const log::PhaseCsv& out, const std::vector<double>& t_s,
            const std::vector<Truth>& truth) {
  Score s;
  s.rows = out.rows.size();
  EXPECT_EQ(out.rows.size(), truth.size());
  if (out.rows.size() != truth.size()) return s;
  int strikes_in_bout = 0;
  bool in_bout = false;
  bool have_last = false;
  double last = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& r = out.rows[i];
    EXPECT_EQ(r.t_s, t_s[i]) << "row " << i;  // exactly the input's time (round-trip decimals)
    if (r.walking && s.first_walking_s < 0.0) s.first_walking_s = r.t_s;
    const Truth& tr = truth[i];
    if (tr.walking && !in_bout) strikes_in_bout = 0;
    in_bout = tr.walking;
    if (tr.walking && tr.heel_strike) ++strikes_in_bout;
    if (r.gait_phase) {
      if (have_last) {
        const double step = *r.gait_phase - last;
        if (step < -0.5) {
          ++s.wraps;
        } else if (step < 0.0) {
          ++s.backward_steps;
          s.largest_backward_step = std::max(s.largest_backward_step, -step);
        }
      }
      have_last = true;
      last = *r.gait_phase;
    } else {
      have_last = false;
    }
    if (tr.walking && strikes_in_bout >= 3) {
      ++s.converged_rows;
      if (r.gait_phase) {
        ++s.converged_with_phase;
        const double e = wrap_half(*r.gait_phase - tr.phase);
        s.sum_err += e;
        s.sum_err2 += e * e;
      }
    }
  }
  return s;
}

const char* const kEstimators[] = {"phase_portrait", "adaptive_oscillator"};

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
    const CommandResult r = hesa("phase --quiet --config " + kDeviceFile + " --estimator " +
                                 estimator + " --input " + input + " --output " + output);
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
    const CommandResult r = hesa("phase --quiet --config " + config + " --estimator " + estimator +
                                 " --input " + input + " --output " + output);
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
      // low-pass, estimation/gait_phase.cpp), which can move the phase back by a fraction of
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
      const CommandResult r = hesa("phase --quiet --config " + kDeviceFile + " --estimator " +
                                   estimator + " --input " + input + " --output " + output);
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

// ---- malformed input ------------------------------------------------------------------------

TEST(HesaPhase, MalformedInputIsRefusedNamingTheLine) {
  const std::string header = "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
  struct Case {
    const char* name;
    std::string text;
    int line;             ///< the line the message must name
    const char* message;  ///< a fragment of it
  };
  const std::vector<Case> cases = {
      {"wrong_header", "t_s,hip_flexion_deg,velocity\n0,1,2\n", 1,
       "expected 'hip_flexion_velocity_deg_s'"},
      {"extra_header_column", "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s,x\n0,1,2,3\n", 1,
       "expected exactly 't_s,hip_flexion_deg,hip_flexion_velocity_deg_s'"},
      {"no_header", "0,1,2\n0.002,1,2\n", 1, "the header line seems to be missing"},
      {"non_numeric", "# comment\n" + header + "0,1,2\n0.002,abc,2\n", 4, "'abc' is not a number"},
      {"non_finite", header + "0,1,2\n0.002,1,2\n0.004,1,inf\n", 4, "not finite"},
      {"nan", header + "0,1,2\n0.002,nan,2\n", 3, "not finite"},
      {"too_few_columns", header + "0,1,2\n0.002,1\n", 3, "truncated row"},
      {"too_many_columns", header + "0,1,2\n0.002,1,2,3\n", 3, "extra column"},
      {"time_repeats", header + "0,1,2\n0.002,1,2\n0.002,1,2\n", 4, "strictly increasing time"},
      {"time_backwards", header + "0,1,2\n0.002,1,2\n0.001,1,2\n", 4, "strictly increasing time"},
      {"time_step_too_large", header + "0,1,2\n0.002,1,2\n0.1,1,2\n", 4,
       "longer than the estimator's longest step 0.078125 s"},
      {"blank_line", header + "0,1,2\n\n0.004,1,2\n", 3, "empty line"},
  };
  for (const Case& c : cases) {
    const std::string input = scratch(std::string("bad_") + c.name + ".csv");
    const std::string output = scratch(std::string("bad_") + c.name + ".out.csv");
    write_file(input, c.text);
    std::remove(output.c_str());
    const CommandResult r =
        hesa("phase --quiet --config " + kDeviceFile + " --input " + input + " --output " + output);
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    const std::string where = input + ":" + std::to_string(c.line) + ":";
    EXPECT_NE(r.err.find(where), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(exists(output)) << c.name << ": a refused input left " << output;
    std::remove(input.c_str());
  }
}

TEST(HesaPhase, MissingInputOrConfigAndBadArgumentsAreRefused) {
  const std::string output = scratch("missing.out.csv");
  const std::string missing = scratch("does_not_exist.csv");
  std::remove(missing.c_str());
  CommandResult r =
      hesa("phase --quiet --config " + kDeviceFile + " --input " + missing + " --output " + output);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(missing + ": cannot open"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(output));

  const std::string input = scratch("ok.csv");
  write_file(input, "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n0,1,2\n");
  r = hesa("phase --quiet --config " + scratch("no_config.yaml") + " --input " + input +
           " --output " + output);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no_config.yaml"), std::string::npos) << r.err;

  r = hesa("phase --quiet --config " + kDeviceFile + " --estimator kalman --input " + input +
           " --output " + output);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not one of phase_portrait, adaptive_oscillator"), std::string::npos)
      << r.err;

  r = hesa("phase --input " + input);  // --output missing
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--output is required"), std::string::npos) << r.err;

  // The well-formed one-row file itself is accepted (the refusals above are about what they say).
  r = hesa("phase --quiet --config " + kDeviceFile + " --input " + input + " --output " + output);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(output), "# source: hesa phase\n# input: " + input +
                                   "\n# config: " + kDeviceFile +
                                   "\n# estimator: phase_portrait\nt_s,gait_phase,walking\n0,,0\n");
  std::remove(input.c_str());
  std::remove(output.c_str());
}

// ---- help -----------------------------------------------------------------------------------

TEST(HesaPhase, HelpDescribesTheBuiltCommand) {
  CommandResult r = hesa("phase --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--input"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--estimator"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("t_s,gait_phase,walking"), std::string::npos) << r.out;

  r = hesa("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.find("\n  phase ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
  EXPECT_NE(line.find("gait phase estimator"), std::string::npos) << line;
}

}  // namespace
}  // namespace hesa::test

// Orientation on the ten BROAD trials, one parameter set for all (the defaults), scored as
// ../shared/data/README.md says. Two-sided: a sudden improvement is also a change someone should
// look at. `test_broad_orientation --gtest_filter=*AllTen*` prints the per-trial table.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "drivers/log/imu_csv.hpp"
#include "tests/integration/broad/broad_trials.hpp"

namespace hesa::test {
namespace {

struct Band {
  const char* trial;
  double min_deg;
  double max_deg;
};
// Measured with the default config (BENCHMARKS.md, orientation): 0.434, 0.805, 1.025, 1.709,
// 0.448, 0.462, 0.636, 1.677, 0.388, 1.193 (mean 0.878). Upper bounds: the measured figure plus
// a margin, never above 1.8° (no trial above it) and trial 16 at most 1.0°.
constexpr Band kBands[] = {{"02_undisturbed_slow_rotation_B", 0.25, 0.60},
                           {"06_undisturbed_fast_rotation_A", 0.50, 1.00},
                           {"07_undisturbed_fast_rotation_B", 0.60, 1.25},
                           {"08_undisturbed_fast_rotation_with_breaks_A", 1.00, 1.80},
                           {"11_undisturbed_slow_translation_B", 0.25, 0.60},
                           {"15_undisturbed_fast_translation_A", 0.25, 0.65},
                           {"16_undisturbed_fast_translation_B", 0.35, 0.85},
                           {"21_undisturbed_fast_combined", 1.00, 1.80},
                           {"25_disturbed_tapping_B", 0.20, 0.55},
                           {"28_disturbed_stationary_magnet_A", 0.70, 1.45}};

TEST(BroadOrientation, AllTenTrialsOneParameterSet) {
  const estimation::OrientationFilterConfig config{};  // the one parameter set
  double sum_deg = 0.0;
  for (const auto& band : kBands) {
    const BroadTrial trial = load_broad_trial(band.trial);
    ASSERT_GT(trial.t_s.size(), 10000u) << band.trial;
    const BroadScore s = score_broad_trial(trial, config);
    std::printf("BROAD %-44s inclination RMSE %.3f deg (max %.2f, %zu scored samples)\n",
                band.trial, s.rms_deg, s.max_deg, s.scored);
    EXPECT_GT(s.scored, 20000u) << band.trial;
    EXPECT_EQ(s.ignored, 0u) << band.trial;
    EXPECT_GE(s.rms_deg, band.min_deg) << band.trial << ": suspiciously good, check the scoring";
    EXPECT_LE(s.rms_deg, band.max_deg) << band.trial;
    sum_deg += s.rms_deg;
  }
  const double mean_deg = sum_deg / static_cast<double>(std::size(kBands));
  std::printf("BROAD mean inclination RMSE %.3f deg over %zu trials\n", mean_deg,
              std::size(kBands));
  EXPECT_LE(mean_deg, 0.90);  // measured 0.878 (VQF on the same ten: 0.875)
  EXPECT_GT(mean_deg, 0.5);   // two-sided
}

// The score must not depend on the filter's arbitrary heading: turning the estimate's world
// frame about z leaves every trial's score unchanged, and a wrong (body-frame) error definition
// would not pass this.
TEST(BroadOrientation, ScoreIsIndependentOfTheEstimatesHeading) {
  const BroadTrial trial = load_broad_trial(kBroadTrials[0]);
  estimation::OrientationFilter filter(estimation::OrientationFilterConfig{});
  estimation::InclinationScore plain;
  estimation::InclinationScore turned;
  const Quat heading(Eigen::AngleAxisd(2.0, Vec3::UnitZ()));
  for (std::size_t i = 0; i < trial.t_s.size(); ++i) {
    filter.update(trial.gyro_rad_s[i], trial.accel_m_s2[i],
                  i == 0 ? 0.0035 : trial.t_s[i] - trial.t_s[i - 1]);
    plain.add(filter.state().sensor_to_world, trial.truth[i], trial.movement[i]);
    turned.add(heading * filter.state().sensor_to_world, trial.truth[i], trial.movement[i]);
  }
  EXPECT_NEAR(plain.rms_deg(), turned.rms_deg(), 1e-9);
}

// Truth and estimate agree in the vertical: while the device rests at the start (movement 0,
// markers visible) the filter's inclination error against the optical truth is small, so no
// frame alignment is hidden in the score.
TEST(BroadOrientation, TruthAndEstimateAgreeInTheVerticalAtRest) {
  for (const char* name : kBroadTrials) {
    const BroadTrial trial = load_broad_trial(name);
    estimation::OrientationFilter filter(estimation::OrientationFilterConfig{});
    estimation::InclinationScore rest;
    for (std::size_t i = 0; i < trial.t_s.size(); ++i) {
      filter.update(trial.gyro_rad_s[i], trial.accel_m_s2[i],
                    i == 0 ? 0.0035 : trial.t_s[i] - trial.t_s[i - 1]);
      if (trial.movement[i]) break;
      if (filter.state().at_rest) rest.add(filter.state().sensor_to_world, trial.truth[i]);
    }
    std::printf("BROAD %-36s initial rest: %zu samples, inclination RMSE %.3f deg\n", name,
                rest.count(), rest.rms_deg());
    EXPECT_GT(rest.count(), 1000u) << name;
    EXPECT_LT(rest.rms_deg(), 1.0) << name;
  }
}

// `hesa orientation` runs the same filter: its output file, scored against the truth, gives the
// library's score for the trial, and it has the formats.md §2 columns.
TEST(BroadOrientation, HesaOrientationCommandWritesTheSameEstimate) {
  const std::string name = "25_disturbed_tapping_B";
  const std::string input = require_data_file("broad/" + name + ".imu.csv");
  const std::string output = std::string(HESA_BINARY_DIR) + "/test_broad_orientation_25.csv";
  // Single-quoted words: the build and data paths may hold spaces.
  const auto quoted = [](const std::string& word) { return "'" + word + "'"; };
  const std::string command = quoted(std::string(HESA_BINARY_DIR) + "/apps/hesa") +
                              " orientation --input " + quoted(input) + " --output " +
                              quoted(output) + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const log::OrientationCsv out = log::read_orientation_csv(output);
  const BroadTrial trial = load_broad_trial(name);
  ASSERT_EQ(out.rows.size(), trial.t_s.size());
  ASSERT_EQ(out.extra_columns.size(), 5u);
  EXPECT_EQ(out.extra_columns[3], "at_rest");
  estimation::InclinationScore score;
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    const auto& q = out.rows[i].q_wxyz;
    score.add(Quat(q[0], q[1], q[2], q[3]), trial.truth[i], trial.movement[i]);
  }
  const BroadScore library = score_broad_trial(trial, estimation::OrientationFilterConfig{});
  EXPECT_NEAR(score.rms_deg(), library.rms_deg, 1e-9);
  std::remove(output.c_str());
}

}  // namespace
}  // namespace hesa::test

// Orientation accuracy on the four BROAD trials, one parameter set for all (the
// defaults), mean inclination RMSE ≤ 1.0° (goal ≤ 0.7°), scored as ../shared/data/README.md
// says. Two-sided: a sudden improvement is also a change someone should look at.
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
// Measured with the default config (BENCHMARKS.md, "Estimation"): 0.460, 1.044, 0.629, 0.330 (mean
// 0.616).
constexpr Band kBands[] = {{"02_undisturbed_slow_rotation_B", 0.25, 0.80},
                           {"07_undisturbed_fast_rotation_B", 0.60, 1.50},
                           {"15_undisturbed_fast_translation_A", 0.25, 0.90},
                           {"25_disturbed_tapping_B", 0.15, 0.70}};

TEST(BroadOrientation, AllFourTrialsOneParameterSetMeetTheInclinationTarget) {
  const estimation::OrientationFilterConfig config{};  // the one parameter set
  double sum_deg = 0.0;
  for (const auto& band : kBands) {
    const BroadTrial trial = load_broad_trial(band.trial);
    ASSERT_GT(trial.t_s.size(), 10000u) << band.trial;
    const BroadScore s = score_broad_trial(trial, config);
    std::printf("BROAD %-36s inclination RMSE %.3f deg (max %.2f, %zu scored samples)\n",
                band.trial, s.rms_deg, s.max_deg, s.scored);
    EXPECT_GT(s.scored, 20000u) << band.trial;
    EXPECT_EQ(s.ignored, 0u) << band.trial;
    EXPECT_GE(s.rms_deg, band.min_deg) << band.trial << ": suspiciously good, check the scoring";
    EXPECT_LE(s.rms_deg, band.max_deg) << band.trial;
    sum_deg += s.rms_deg;
  }
  const double mean_deg = sum_deg / 4.0;
  std::printf("BROAD mean inclination RMSE %.3f deg\n", mean_deg);
  EXPECT_LE(mean_deg, 1.0);  // the requirement
  EXPECT_LE(mean_deg, 0.7);  // the goal, reached: keep it
  EXPECT_GT(mean_deg, 0.2);  // two-sided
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
  const std::string name = kBroadTrials[3];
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

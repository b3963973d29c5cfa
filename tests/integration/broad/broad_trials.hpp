// Test-only helpers for the BROAD orientation trials (../shared/data/broad): loading through the
// drivers/log readers, and the scoring loop of ../shared/data/README.md.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/math_types.hpp"
#include "drivers/log/imu_csv.hpp"
#include "estimation/inclination_error.hpp"
#include "estimation/orientation_filter.hpp"
#include "tests/support/data_dir.hpp"

namespace hesa::test {

inline const char* const kBroadTrials[] = {"02_undisturbed_slow_rotation_B",
                                           "06_undisturbed_fast_rotation_A",
                                           "07_undisturbed_fast_rotation_B",
                                           "08_undisturbed_fast_rotation_with_breaks_A",
                                           "11_undisturbed_slow_translation_B",
                                           "15_undisturbed_fast_translation_A",
                                           "16_undisturbed_fast_translation_B",
                                           "21_undisturbed_fast_combined",
                                           "25_disturbed_tapping_B",
                                           "28_disturbed_stationary_magnet_A"};

struct BroadTrial {
  std::vector<double> t_s;
  std::vector<Vec3> gyro_rad_s;
  std::vector<Vec3> accel_m_s2;
  std::vector<Quat> truth;  ///< NaN where markers were lost
  std::vector<bool> movement;
};

/// Loads `<data>/broad/<name>.imu.csv` and `.truth.csv` with the drivers/log readers; throws
/// naming the file when one is missing or malformed, or when the two files do not line up.
inline BroadTrial load_broad_trial(const std::string& name) {
  const std::string imu_path = require_data_file("broad/" + name + ".imu.csv");
  const std::string truth_path = require_data_file("broad/" + name + ".truth.csv");
  const log::ImuCsv imu = log::read_imu_csv(imu_path);
  const log::TruthCsv truth = log::read_truth_csv(truth_path);
  if (imu.samples.size() != truth.rows.size()) {
    throw std::runtime_error(imu_path + " and " + truth_path + ": row counts differ");
  }
  BroadTrial t;
  for (std::size_t i = 0; i < imu.samples.size(); ++i) {
    const log::ImuCsvSample& s = imu.samples[i];
    const log::TruthRow& r = truth.rows[i];
    if (std::abs(s.t_s - r.t_s) > 1e-6) {
      throw std::runtime_error(imu_path + ": t_s of row " + std::to_string(i + 1) +
                               " differs from the truth file's");
    }
    t.t_s.push_back(s.t_s);
    t.gyro_rad_s.emplace_back(s.gyr_rad_s[0], s.gyr_rad_s[1], s.gyr_rad_s[2]);
    t.accel_m_s2.emplace_back(s.acc_m_s2[0], s.acc_m_s2[1], s.acc_m_s2[2]);
    t.truth.emplace_back(r.q_wxyz[0], r.q_wxyz[1], r.q_wxyz[2], r.q_wxyz[3]);
    t.movement.push_back(r.movement);
  }
  return t;
}

struct BroadScore {
  double rms_deg = 0.0;
  double max_deg = 0.0;
  std::size_t scored = 0;
  std::uint64_t ignored = 0;
};

/// Runs the filter over a trial (dt from the timestamps) and scores the movement samples.
inline BroadScore score_broad_trial(const BroadTrial& t,
                                    const estimation::OrientationFilterConfig& config) {
  estimation::OrientationFilter filter(config);
  estimation::InclinationScore score;
  for (std::size_t i = 0; i < t.t_s.size(); ++i) {
    const double dt = i == 0 ? config.nominal_time_step_s : t.t_s[i] - t.t_s[i - 1];
    filter.update(t.gyro_rad_s[i], t.accel_m_s2[i], dt);
    score.add(filter.state().sensor_to_world, t.truth[i], t.movement[i]);
  }
  return {score.rms_deg(), score.max_deg(), score.count(), filter.state().ignored_samples};
}

}  // namespace hesa::test

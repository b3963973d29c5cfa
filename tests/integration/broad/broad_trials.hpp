// Test-only helpers for the BROAD orientation trials: a minimal imu-csv / truth parser (local to
// this test until the drivers/log readers land on main) and the scoring loop.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/math_types.hpp"
#include "estimation/inclination_error.hpp"
#include "estimation/orientation_filter.hpp"

namespace hesa::test {

inline const char* const kBroadTrials[] = {
    "02_undisturbed_slow_rotation_B", "07_undisturbed_fast_rotation_B",
    "15_undisturbed_fast_translation_A", "25_disturbed_tapping_B"};

inline std::string data_dir() {
  const char* env = std::getenv("HESA_DATA_DIR");
  return (env != nullptr && *env != '\0') ? std::string(env) : std::string(HESA_DEFAULT_DATA_DIR);
}

/// Rows of numbers of a CSV with `#` comments and one header line; throws naming file and line.
inline std::vector<std::vector<double>> read_numeric_csv(const std::string& path,
                                                         std::size_t columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (set HESA_DATA_DIR?)");
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header_seen = false;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    std::vector<double> row;
    const char* p = line.c_str();
    for (std::size_t c = 0; c < columns; ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column " +
                                 std::to_string(c + 1) + " is not a number");
      }
      row.push_back(v);
      p = end;
      if (c + 1 < columns) {
        if (*p != ',') {
          throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " +
                                   std::to_string(columns) + " columns");
        }
        ++p;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

struct BroadTrial {
  std::vector<double> t_s;
  std::vector<Vec3> gyro_rad_s;
  std::vector<Vec3> accel_m_s2;
  std::vector<Quat> truth;  ///< NaN where markers were lost
  std::vector<bool> movement;
};

inline BroadTrial load_broad_trial(const std::string& name) {
  const std::string base = data_dir() + "/broad/" + name;
  const auto imu = read_numeric_csv(base + ".imu.csv", 7);
  const auto truth = read_numeric_csv(base + ".truth.csv", 6);
  if (imu.size() != truth.size()) {
    throw std::runtime_error(base + ": imu and truth row counts differ");
  }
  BroadTrial t;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (std::abs(imu[i][0] - truth[i][0]) > 1e-6) {
      throw std::runtime_error(base + ": imu and truth times differ at row " + std::to_string(i));
    }
    t.t_s.push_back(imu[i][0]);
    t.gyro_rad_s.emplace_back(imu[i][1], imu[i][2], imu[i][3]);
    t.accel_m_s2.emplace_back(imu[i][4], imu[i][5], imu[i][6]);
    t.truth.emplace_back(truth[i][1], truth[i][2], truth[i][3], truth[i][4]);
    t.movement.push_back(truth[i][5] == 1.0);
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

// What the `hesa phase` end-to-end tests share: running the `hesa` binary (every argument
// shell-quoted, so paths may hold spaces), scratch files in the build tree, and scoring an
// output file against a known truth phase.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "drivers/log/angle_csv.hpp"

namespace hesa::test {

extern const std::string kHesa;        ///< the hesa binary of this build
extern const std::string kDeviceFile;  ///< config/hesa.yaml of this source tree
inline const char* const kEstimators[] = {"phase_portrait", "adaptive_oscillator"};

/// A file in the build tree, private to these tests; removed if a previous run left it.
std::string scratch(const std::string& name);
void write_file(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);
bool exists(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `hesa ARGS...` (stdout and stderr captured).
CommandResult hesa(const std::vector<std::string>& args);

struct Truth {
  double phase = 0.0;
  bool walking = false;
  bool heel_strike = false;
};

/// One `t_s,hip_flexion_deg,hip_flexion_velocity_deg_s` row, round-trip decimals.
std::string angle_row(double t_s, double deg, double deg_s);

inline double wrap01(double x) { return x - std::floor(x); }
inline double wrap_half(double x) { return x - std::round(x); }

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

/// Scores an output against the truth. Converged: from the `from_strike`-th truth heel strike
/// after the onset of each truth walking bout on (3: converged within 3 strides; 4: after the
/// third stride), while walking.
Score score(const log::PhaseCsv& out, const std::vector<double>& t_s,
            const std::vector<Truth>& truth, int from_strike = 3);

}  // namespace hesa::test

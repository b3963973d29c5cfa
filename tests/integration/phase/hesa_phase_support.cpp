#include "tests/integration/phase/hesa_phase_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hesa::test {
namespace {

std::string shell_quoted(const std::string& word) {
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

const std::string kHesa = std::string(HESA_BINARY_DIR) + "/apps/hesa";
const std::string kDeviceFile = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";

std::string scratch(const std::string& name) {
  // Fresh for every run: hesa phase refuses to replace an existing output without --force.
  const std::string path = std::string(HESA_BINARY_DIR) + "/test_hesa_phase_" + name;
  std::remove(path.c_str());
  return path;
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

CommandResult hesa(const std::vector<std::string>& args) {
  // Per test (ctest may run the tests of this file in parallel).
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = scratch(test + ".stdout.txt");
  const std::string err = scratch(test + ".stderr.txt");
  std::string command = shell_quoted(kHesa);
  for (const std::string& a : args) command += " " + shell_quoted(a);
  command += " > " + shell_quoted(out) + " 2> " + shell_quoted(err);
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

std::string angle_row(double t_s, double deg, double deg_s) {
  char line[128];
  std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", t_s, deg, deg_s);
  return line;
}

Score score(const log::PhaseCsv& out, const std::vector<double>& t_s,
            const std::vector<Truth>& truth, int from_strike) {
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
    if (tr.walking && strikes_in_bout >= from_strike) {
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

}  // namespace hesa::test

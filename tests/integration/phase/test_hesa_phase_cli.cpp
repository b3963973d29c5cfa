// `hesa phase` end to end on bad input and arguments: every malformed input gives exit 1, a
// message naming FILE:LINE, and no output file; missing files and bad arguments are refused
// with what was wrong; `hesa phase --help` exits 0 and `hesa --help` lists phase with its
// description.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "drivers/log/angle_csv.hpp"
#include "tests/integration/phase/hesa_phase_support.hpp"

namespace hesa::test {
namespace {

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
      {"time_step_too_large", header + "0,1,2\n0.002,1,2\n0.2,1,2\n", 4,
       "longer than the estimator's longest step 0.125 s"},
      {"blank_line", header + "0,1,2\n\n0.004,1,2\n", 3, "empty line"},
  };
  for (const Case& c : cases) {
    const std::string input = scratch(std::string("bad_") + c.name + ".csv");
    const std::string output = scratch(std::string("bad_") + c.name + ".out.csv");
    write_file(input, c.text);
    std::remove(output.c_str());
    const CommandResult r =
        hesa({"phase", "--quiet", "--config", kDeviceFile, "--input", input, "--output", output});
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
      hesa({"phase", "--quiet", "--config", kDeviceFile, "--input", missing, "--output", output});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(missing + ": cannot open"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(output));

  const std::string input = scratch("ok.csv");
  write_file(input, "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n0,1,2\n");
  r = hesa({"phase", "--quiet", "--config", scratch("no_config.yaml"), "--input", input, "--output",
            output});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no_config.yaml"), std::string::npos) << r.err;

  r = hesa({"phase", "--quiet", "--config", kDeviceFile, "--estimator", "kalman", "--input", input,
            "--output", output});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not one of phase_portrait, adaptive_oscillator"), std::string::npos)
      << r.err;

  r = hesa({"phase", "--input", input});  // --output missing
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--output is required"), std::string::npos) << r.err;

  // The well-formed one-row file itself is accepted (the refusals above are about what they say).
  r = hesa({"phase", "--quiet", "--config", kDeviceFile, "--input", input, "--output", output});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(output), "# source: hesa phase\n# input: " + input +
                                   "\n# config: " + kDeviceFile +
                                   "\n# estimator: phase_portrait\nt_s,gait_phase,walking\n0,,0\n");
  std::remove(input.c_str());
  std::remove(output.c_str());
}

// ---- help -----------------------------------------------------------------------------------

TEST(HesaPhase, HelpDescribesTheBuiltCommand) {
  CommandResult r = hesa({"phase", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--input"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--estimator"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("t_s,gait_phase,walking"), std::string::npos) << r.out;

  r = hesa({"--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.find("\n  phase ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
  EXPECT_NE(line.find("gait phase estimator"), std::string::npos) << line;
}

}  // namespace
}  // namespace hesa::test

// The phase output reader (drivers/log/angle_csv.hpp, docs/log-formats.md "Angle file and
// phase output"): exact values of a good file and every refusal with its exact line, column and
// message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "drivers/log/angle_csv.hpp"
#include "tests/unit/log/angle_csv_test_support.hpp"

namespace hesa::log {
namespace {

using namespace hesa::log::test;

// ---- phase output ----------------------------------------------------------------------------

TEST(PhaseCsv, GoodFileReadsMetadataAndEveryValueExactly) {
  const std::string text =
      "# source: hesa phase\n"
      "# input: ANGLES.csv\n"
      "# estimator: phase_portrait\n" +
      kPhaseHeader +
      "2.248,,0\n"
      "2.25,,1\n"    // walking, no valid phase yet
      "2.252,0,1\n"  // heel strike
      "# comment\n"
      "2.254,0.92,1\n"
      "2.256,0.9999999999999999,1\n"
      "1e1,,0\n";
  const PhaseCsv f = read_phase_csv_from_string(text, "in.csv");
  ASSERT_EQ(f.metadata.entries.size(), 3u);
  EXPECT_EQ(*f.metadata.find("source"), "hesa phase");
  EXPECT_EQ(*f.metadata.find("input"), "ANGLES.csv");
  EXPECT_EQ(*f.metadata.find("estimator"), "phase_portrait");
  ASSERT_EQ(f.rows.size(), 6u);
  const std::vector<double> t = {2.248, 2.25, 2.252, 2.254, 2.256, 10.0};
  const std::vector<bool> walking = {false, true, true, true, true, false};
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    EXPECT_EQ(f.rows[i].t_s, t[i]) << i;
    EXPECT_EQ(f.rows[i].walking, walking[i]) << i;
  }
  EXPECT_FALSE(f.rows[0].gait_phase.has_value());
  EXPECT_FALSE(f.rows[1].gait_phase.has_value());
  ASSERT_TRUE(f.rows[2].gait_phase.has_value());
  EXPECT_EQ(*f.rows[2].gait_phase, 0.0);
  EXPECT_EQ(f.rows[3].gait_phase.value_or(-1.0), 0.92);
  EXPECT_EQ(f.rows[4].gait_phase.value_or(-1.0), 0.9999999999999999);
  EXPECT_FALSE(f.rows[5].gait_phase.has_value());

  EXPECT_TRUE(read_phase_csv_from_string(kPhaseHeader, "in.csv").rows.empty());  // no rows: fine
}

TEST(PhaseCsv, FileAndStringReadTheSame) {
  const std::string text = kPhaseHeader + "0,,0\n0.002,0.5,1\n";
  const auto path = scratch("good.phase.csv");
  write_file(path, text);
  const PhaseCsv from_file = read_phase_csv(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(from_file.rows.size(), 2u);
  EXPECT_EQ(from_file.rows[1].t_s, 0.002);
  EXPECT_EQ(from_file.rows[1].gait_phase.value_or(-1.0), 0.5);
  EXPECT_TRUE(from_file.rows[1].walking);
  EXPECT_FALSE(from_file.rows[0].walking);
  try {
    (void)read_phase_csv(path.string());
    ADD_FAILURE() << "missing file read";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.line(), 0u);
    EXPECT_EQ(
        std::string(e.what()),
        path.string() + ": cannot open for reading: No such file or directory; check the path");
  }
}

TEST(PhaseCsv, Refusals) {
  const std::string rows = "# source: hesa phase\n" + kPhaseHeader + "0,,0\n";  // case row: 4
  const std::string t = "in.csv:4: column 1 (t_s): ";
  const std::string p = "in.csv:4: column 2 (gait_phase): ";
  const std::string w = "in.csv:4: column 3 (walking): ";
  const std::string strict =
      "; rows must come in strictly increasing time (the estimator needs a positive time step)";
  const std::vector<Refused> cases = {
      {"empty_file", "", 0, 0, "in.csv: empty file; expected the header line " + kExpectPhase},
      {"wrong_header", "t_s,phase,walking\n", 1, 2,
       "in.csv:1: column 2 (gait_phase): header line has 'phase' as column 2; expected "
       "'gait_phase' (the header must start with " +
           kExpectPhase + ")"},
      {"angle_file_given", kAngleHeader + "0,1,2\n", 1, 2,
       "in.csv:1: column 2 (gait_phase): header line has 'hip_flexion_deg' as column 2; expected "
       "'gait_phase' (the header must start with " +
           kExpectPhase + ")"},
      {"extra_header_column", "t_s,gait_phase,walking,torque\n", 1, 4,
       "in.csv:1: column 4 (torque): the header has 4 columns; expected exactly " + kExpectPhase +
           " (remove the other columns)"},
      {"crlf", kPhaseHeader + "0,,0\r\n", 2, 0,
       "in.csv:2: CRLF line end; formats.md requires '\\n' line ends (convert the file, e.g. "
       "dos2unix)"},
      {"no_final_newline", rows + "0.002,,0", 4, 0,
       "in.csv:4: last line has no '\\n' line end: the file is truncated (torn write?)"},
      {"blank_line", rows + "\n0.002,,0\n", 4, 0,
       "in.csv:4: empty line; expected a data row (remove blank lines)"},
      {"phase_one", rows + "0.002,1,1\n", 4, 2, p + "gait_phase '1' is not in [0, 1)"},
      {"phase_above_one", rows + "0.002,1.5,1\n", 4, 2, p + "gait_phase '1.5' is not in [0, 1)"},
      {"phase_negative", rows + "0.002,-0.1,1\n", 4, 2, p + "gait_phase '-0.1' is not in [0, 1)"},
      {"phase_nan", rows + "0.002,nan,1\n", 4, 2,
       p + "'nan' is not finite; expected a finite decimal number"},
      {"phase_inf", rows + "0.002,inf,1\n", 4, 2,
       p + "'inf' is not finite; expected a finite decimal number"},
      {"phase_non_numeric", rows + "0.002,half,1\n", 4, 2,
       p + "'half' is not a number; expected a decimal number"},
      {"phase_while_not_walking", rows + "0.002,0.5,0\n", 4, 2,
       p + "gait phase given while walking is 0; expected an empty cell"},
      {"walking_two", rows + "0.002,,2\n", 4, 3,
       w + "'2' is outside the walking flag range [0, 1]"},
      {"walking_negative", rows + "0.002,,-1\n", 4, 3,
       w + "'-1' is outside the walking flag range [0, 1]"},
      {"walking_decimal", rows + "0.002,0.5,1.0\n", 4, 3,
       w + "'1.0' is not an integer; expected decimal digits"},
      {"walking_word", rows + "0.002,0.5,yes\n", 4, 3,
       w + "'yes' is not an integer; expected decimal digits"},
      {"walking_empty", rows + "0.002,0.5,\n", 4, 3, w + "empty cell; expected an integer"},
      {"truncated_row", rows + "0.002,0.5\n", 4, 3,
       w + "truncated row: it has 2 columns; expected 3 (the header's columns)"},
      {"extra_cell", rows + "0.002,0.5,1,0\n", 4, 4,
       "in.csv:4: column 4: extra column: the row has more than the header's 3 columns"},
      {"time_empty", rows + ",,0\n", 4, 1, t + "empty cell; expected a decimal number"},
      {"time_inf", rows + "inf,,0\n", 4, 1,
       t + "'inf' is not finite; expected a finite decimal number"},
      {"time_repeats", rows + "0,,0\n", 4, 1, t + "t_s 0 repeats the previous row's 0" + strict},
      {"time_backwards", rows + "-0.002,,0\n", 4, 1,
       t + "t_s -0.002 is before the previous row's 0" + strict},
  };
  for (const Refused& c : cases) expect_refused(c, read_phases);
}

}  // namespace
}  // namespace hesa::log

// Every file of tests/data/log/bad/ is refused with the line, column and message fragment that
// bad/EXPECTED.tsv gives for it (generated with tests/data/log/make_bad_corpus.py), read both
// from its file and from memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/log/angle_csv.hpp"
#include "drivers/log/imu_csv.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/replay_out.hpp"

namespace hesa::log {
namespace {

const std::filesystem::path kBadDir = std::filesystem::path(HESA_SOURCE_DIR) / "tests/data/log/bad";

struct BadCase {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;
  std::string fragment;
};

std::vector<BadCase> load_table() {
  std::ifstream in(kBadDir / "EXPECTED.tsv");
  std::vector<BadCase> cases;
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream is(row);
    BadCase c;
    std::string line, column;
    std::getline(is, c.file, '\t');
    std::getline(is, line, '\t');
    std::getline(is, column, '\t');
    std::getline(is, c.fragment);
    c.line = std::stoul(line);
    c.column = std::stoul(column);
    cases.push_back(c);
  }
  return cases;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Reads `path` with the reader its name prefix selects; from memory when `text` is given.
void read_with_prefix(const std::string& name, const std::string& path, const std::string* text) {
  auto starts = [&](const char* p) { return name.rfind(p, 0) == 0; };
  if (starts("raw_")) {
    text ? (void)read_raw_log_from_string(*text, path) : (void)read_raw_log(path);
  } else if (starts("imu_")) {
    text ? (void)read_imu_csv_from_string(*text, path) : (void)read_imu_csv(path);
  } else if (starts("truth_")) {
    text ? (void)read_truth_csv_from_string(*text, path) : (void)read_truth_csv(path);
  } else if (starts("orient_")) {
    text ? (void)read_orientation_csv_from_string(*text, path) : (void)read_orientation_csv(path);
  } else if (starts("replay_")) {
    text ? (void)read_replay_out_from_string(*text, path) : (void)read_replay_out(path);
  } else {
    FAIL() << name << ": no reader for this prefix";
  }
}

TEST(BadCorpus, TableCoversEveryFileAndHasTheRequiredCases) {
  const auto cases = load_table();
  std::set<std::string> listed;
  for (const auto& c : cases)
    EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
  std::set<std::string> present;
  for (const auto& e : std::filesystem::directory_iterator(kBadDir)) {
    const std::string n = e.path().filename().string();
    if (n != "EXPECTED.tsv" && n != ".gitattributes") present.insert(n);
  }
  EXPECT_EQ(listed, present);
  EXPECT_GE(cases.size(), 21u);
  for (const char* required :
       {"raw_truncated_row.csv", "raw_extra_column.csv", "raw_non_numeric_cell.csv",
        "raw_wrong_device_name.csv", "raw_backwards_time.csv", "raw_header_missing.csv"}) {
    EXPECT_EQ(listed.count(required), 1u) << required;
  }
}

class BadFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadFile, RefusedWithLineColumnAndMessage) {
  const BadCase& c = GetParam();
  const std::string path = (kBadDir / c.file).string();
  const std::string text = slurp(path);
  for (const std::string* source : {static_cast<const std::string*>(nullptr), &text}) {
    SCOPED_TRACE(source ? "from memory" : "from file");
    try {
      read_with_prefix(c.file, path, source);
      ADD_FAILURE() << c.file << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.column(), c.column) << e.what();
      EXPECT_NE(e.message().find(c.fragment), std::string::npos)
          << "message: " << e.message() << "\nexpected fragment: " << c.fragment;
      // what() carries file and line for the user.
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
  }
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

INSTANTIATE_TEST_SUITE_P(Corpus, BadFile, ::testing::ValuesIn(load_table()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           std::string n = param_info.param.file;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

// The well-formed examples (also the fuzzers' seeds) read, with the row counts written in them.
TEST(GoodCorpus, EveryExampleReads) {
  const auto dir = std::filesystem::path(HESA_SOURCE_DIR) / "tests/data/log/good";
  const auto p = [&](const char* n) { return (dir / n).string(); };
  const RawLog dual = read_raw_log(p("dual_chip.raw.csv"));
  ASSERT_EQ(dual.samples.size(), 3u);
  EXPECT_TRUE(dual.samples[0].has_chip2);
  EXPECT_FALSE(dual.samples[1].has_chip2);
  EXPECT_EQ(dual.samples[2].chip2.accel[1], -8192.0);
  EXPECT_EQ(*dual.header.metadata.find("source"), "hand-written example (tests/data/log/good)");
  const RawLog si = read_raw_log(p("single_chip_si.raw.csv"));
  ASSERT_EQ(si.samples.size(), 3u);
  EXPECT_EQ(si.samples[1].chip2.temperature, 25.25);
  EXPECT_EQ(si.samples[2].chip1.accel[2], 0.5);  // "5E-1"
  EXPECT_EQ(read_imu_csv(p("small.imu.csv")).samples.size(), 2u);
  EXPECT_EQ(read_truth_csv(p("small.truth.csv")).rows.size(), 2u);
  EXPECT_EQ(read_orientation_csv(p("small.orientation.csv")).rows.size(), 2u);
  const ReplayOut replay = read_replay_out(p("small.replay.csv"));
  ASSERT_EQ(replay.rows.size(), 3u);
  EXPECT_EQ(replay.rows[2].mode, Mode::kFault);
  EXPECT_TRUE(replay.rows[2].faults.test(Fault::kEmergencyStop));
  EXPECT_FALSE(replay.rows[2].sides[1].present);
  EXPECT_TRUE(replay.rows[0].sides[1].present);
  std::ifstream angle_file(p("small.angles.csv"));
  std::stringstream angle_text;
  angle_text << angle_file.rdbuf();
  const std::string angle_string = angle_text.str();
  const std::vector<AngleSample> angles =
      read_angle_csv_from_string(angle_string, "small.angles.csv");
  ASSERT_EQ(angles.size(), 3u);
  EXPECT_EQ(angles[2].hip_flexion_velocity_deg_s, -3.0);  // "-3E0"
  const PhaseCsv phase = read_phase_csv(p("small.phase.csv"));
  ASSERT_EQ(phase.rows.size(), 3u);
  EXPECT_FALSE(phase.rows[0].walking);
  EXPECT_FALSE(phase.rows[0].gait_phase.has_value());
  EXPECT_EQ(phase.rows[1].gait_phase.value_or(-1.0), 0.125);
}

}  // namespace
}  // namespace hesa::log

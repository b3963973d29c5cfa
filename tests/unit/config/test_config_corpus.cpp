// SAFETY.md S34: every malformed device file of tests/data/config/bad is refused with its
// message fragment (and line), none crashes; and every safety key, removed, out of range,
// non-finite or of the wrong type, is refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "config/loader.hpp"

namespace hesa {
namespace {

/// safety.engineering_override (S37): the reason for a looser-than-shipped value; optional by
/// design, and a text, so it is not one of SAFETY.md's required numbers tested here.
constexpr const char* kOverrideKey = "engineering_override";

namespace fs = std::filesystem;
const fs::path kBadDir = fs::path(HESA_SOURCE_DIR) / "tests/data/config/bad";
const fs::path kDefaultFile = fs::path(HESA_SOURCE_DIR) / "config/hesa.yaml";

struct Expectation {
  std::string file;
  std::size_t line = 0;  // 0: not checked
  std::string fragment;
};

std::vector<Expectation> read_manifest() {
  std::ifstream in(kBadDir / "EXPECTED.txt");
  EXPECT_TRUE(in.good()) << "missing " << (kBadDir / "EXPECTED.txt");
  std::vector<Expectation> out;
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    const auto a = row.find(" | ");
    const auto b = row.find(" | ", a + 3);
    EXPECT_TRUE(a != std::string::npos && b != std::string::npos) << row;
    if (a == std::string::npos || b == std::string::npos) continue;
    Expectation e;
    e.file = row.substr(0, a);
    const std::string line = row.substr(a + 3, b - a - 3);
    e.line = line == "-" ? 0 : std::stoul(line);
    e.fragment = row.substr(b + 3);
    out.push_back(e);
  }
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Loads text into a fresh HesaConfig; returns the error message, or "" when accepted.
std::string refusal_of(const std::string& text, const std::string& name = "mutated.yaml",
                       config::ConfigError* out = nullptr) {
  HesaConfig c;
  schema::Section root;
  describe(root, c);
  try {
    config::load_string(text, name, root);
  } catch (const config::ConfigError& e) {
    if (out) *out = e;
    return e.what();
  }
  return "";
}

TEST(S34_bad_config_corpus, EveryFileIsListedAndThereAreAtLeastForty) {
  const auto manifest = read_manifest();
  std::map<std::string, int> listed;
  for (const auto& e : manifest) ++listed[e.file];
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_EQ(listed[entry.path().filename().string()], 1)
        << entry.path().filename() << " must be listed exactly once in EXPECTED.txt";
  }
  EXPECT_EQ(files, manifest.size());
  EXPECT_GE(manifest.size(), 40u);
}

TEST(S34_bad_config_corpus, EachFileIsRefusedWithItsFragmentAndLine) {
  const auto manifest = read_manifest();
  ASSERT_FALSE(manifest.empty());
  for (const auto& e : manifest) {
    SCOPED_TRACE(e.file);
    HesaConfig c;
    schema::Section root;
    describe(root, c);
    const std::string path = (kBadDir / e.file).string();
    try {
      config::load_file(path, root);
      ADD_FAILURE() << e.file << " was accepted";
    } catch (const config::ConfigError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find(e.fragment), std::string::npos)
          << "message: " << what << "\nexpected fragment: " << e.fragment;
      EXPECT_EQ(err.file(), path);
      EXPECT_EQ(what.rfind(path, 0), 0u) << "the message starts with the file name: " << what;
      if (e.line != 0) {
        EXPECT_EQ(err.line(), e.line) << what;
        EXPECT_GT(err.column(), 0u);
      }
    }
  }
}

TEST(S34_bad_config_corpus, TheDefaultFileIsClean) {
  const std::string text = read_text(kDefaultFile);
  EXPECT_EQ(refusal_of(text), "");
}

// Every safety key the schema declares, mutated from the default file one at a time.
class S34_every_safety_key : public ::testing::Test {
 protected:
  void SetUp() override {
    text_ = read_text(kDefaultFile);
    describe(root_, config_);
    safety_ = root_.find_section("safety");
    ASSERT_NE(safety_, nullptr);
  }
  /// The default file with the line of safety key `key` replaced by `replacement` (or removed
  /// when replacement is empty); `line` receives its 1-based number.
  std::string with_line(const std::string& key, const std::string& replacement,
                        std::size_t& line) const {
    std::istringstream in(text_);
    std::string out, row;
    std::size_t n = 0;
    bool in_safety = false;
    line = 0;
    while (std::getline(in, row)) {
      ++n;
      if (row.rfind("safety:", 0) == 0) in_safety = true;
      if (in_safety && line == 0 && row.rfind("  " + key + ":", 0) == 0) {
        line = n;
        if (!replacement.empty()) out += "  " + key + ": " + replacement + "\n";
        continue;
      }
      out += row + "\n";
    }
    EXPECT_NE(line, 0u) << key << " is not in config/hesa.yaml";
    return out;
  }
  std::string text_;
  HesaConfig config_;
  schema::Section root_;
  const schema::Section* safety_ = nullptr;
};

TEST_F(S34_every_safety_key, MissingIsRefusedByName) {
  std::size_t count = 0;
  for (const auto& f : safety_->fields()) {
    if (f.key == kOverrideKey) continue;  // the S37 override's reason: optional, not a number
    ASSERT_TRUE(f.required) << f.key << ": a safety key has no default";
    std::size_t line = 0;
    const std::string msg = refusal_of(with_line(f.key, "", line));
    EXPECT_NE(msg.find("safety." + f.key + ": missing required key (a safety key"),
              std::string::npos)
        << msg;
    ++count;
  }
  EXPECT_EQ(count, 31u);  // SAFETY.md's numbers as listed in safety/safety_config.hpp
}

TEST_F(S34_every_safety_key, OutOfRangeNonFiniteAndWrongTypeAreRefusedWithLine) {
  for (const auto& f : safety_->fields()) {
    if (f.key == kOverrideKey) continue;  // the S37 override's reason: optional, not a number
    SCOPED_TRACE(f.key);
    const bool integer = f.type == schema::Type::kInteger;
    const std::string above = integer ? std::to_string(static_cast<long long>(f.max) + 1)
                                      : schema::format_number(f.max * 1.5 + 1.0);
    const std::string below = integer ? std::to_string(static_cast<long long>(f.min) - 1)
                                      : schema::format_number(f.min - 1.0);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {above, "value " + above + " is out of range; allowed: " + schema::allowed_text(f)},
        {below, "value " + below + " is out of range; allowed: " + schema::allowed_text(f)},
        {".nan", "non-finite value '.nan'"},
        {"-.inf", "non-finite value '-.inf'"},
        {"high", "found 'high'; allowed: " + schema::allowed_text(f)},
        {"\"1\"", "found the string \"1\""},
        {"[1, 2]", "found a sequence"},
        {"{a: 1}", "found a map"},
    };
    for (const auto& [value, fragment] : cases) {
      std::size_t line = 0;
      config::ConfigError err("", 0, 0, "", "");
      const std::string msg = refusal_of(with_line(f.key, value, line), "mutated.yaml", &err);
      EXPECT_NE(msg.find("safety." + f.key + ": "), std::string::npos) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg << "\nwant: " << fragment;
      EXPECT_EQ(err.line(), line) << msg;
    }
  }
}

TEST_F(S34_every_safety_key, AtItsBoundsIsAccepted) {
  for (const auto& f : safety_->fields()) {
    if (f.key == kOverrideKey) continue;  // the S37 override's reason: optional, not a number
    SCOPED_TRACE(f.key);
    for (double bound : {f.min, f.max}) {
      // Bounds that break an ordering (derate start vs limit, ratio min vs max) are refused by
      // the ordering, not the range: set only those that keep the defaults ordered.
      const std::string value = f.type == schema::Type::kInteger
                                    ? std::to_string(static_cast<long long>(bound))
                                    : schema::format_number(bound);
      std::size_t line = 0;
      const std::string msg = refusal_of(with_line(f.key, value, line));
      if (!msg.empty()) {
        EXPECT_NE(msg.find("(min >= max)"), std::string::npos) << msg;
      }
    }
  }
}

}  // namespace
}  // namespace hesa

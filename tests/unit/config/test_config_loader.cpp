// The loader on small schemas: each rule of config/loader.hpp, the message shape, all-or-nothing.
#include <gtest/gtest.h>

#include <string>

#include "common/schema.hpp"
#include "config/loader.hpp"
#include "config/schema_doc.hpp"

namespace hesa::config {
namespace {

struct Small {
  double gain_nm = -1.0;
  double low_s = -1.0;
  double high_s = -1.0;
  std::int64_t count = -1;
  std::int64_t range_g = -1;
  bool flag = false;
  std::size_t mode = 99;
  std::string name;
  schema::Triple angles_deg{};
  bool extra_present = true;
  double extra_scale = -1.0;
};

void describe_small(schema::Section& root, Small& c) {
  root.real("gain_nm", c.gain_nm, 0.0, 10.0, "a required real");
  root.real("low_s", c.low_s, 0.0, 5.0, "lower", 1.0);
  root.real("high_s", c.high_s, 0.0, 5.0, "upper", 2.0);
  root.require_less("low_s", "high_s");
  root.integer("count", c.count, 1, 5, "an integer", 3);
  root.integer_of("range_g", c.range_g, {2, 4, 8}, "allowed set", 4);
  root.boolean("flag", c.flag, "a bool", false);
  root.choice("mode", c.mode, {"off", "slow", "fast"}, "a choice", 0);
  root.string("name", c.name, "a string", std::string("unit"));
  root.triple("angles_deg", c.angles_deg, -180.0, 180.0, "three angles",
              schema::Triple{1.0, 2.0, 3.0});
  schema::Section& extra = root.section("extra", "optional", &c.extra_present);
  extra.real("scale", c.extra_scale, 0.5, 2.0, "a required key of an optional section");
}

struct Fixture {
  Small c;
  schema::Section root;
  Fixture() { describe_small(root, c); }
  LoadReport load(const std::string& text) { return load_string(text, "t.yaml", root); }
};

ConfigError refusal(const std::string& text) {
  Fixture f;
  try {
    f.load(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return ConfigError("", 0, 0, "", "");
}

TEST(ConfigLoader, FillsTargetsAndDefaults) {
  Fixture f;
  const LoadReport r = f.load(
      "gain_nm: 2.5\nrange_g: 8\nmode: fast\nname: abc\n"
      "angles_deg: [10, -20.5, 3e1]\nextra:\n  scale: 1.5\n");
  EXPECT_EQ(r.keys, 6u);
  EXPECT_DOUBLE_EQ(f.c.gain_nm, 2.5);
  EXPECT_DOUBLE_EQ(f.c.low_s, 1.0);
  EXPECT_DOUBLE_EQ(f.c.high_s, 2.0);
  EXPECT_EQ(f.c.count, 3);
  EXPECT_EQ(f.c.range_g, 8);
  EXPECT_EQ(f.c.mode, 2u);
  EXPECT_EQ(f.c.name, "abc");
  EXPECT_EQ(f.c.angles_deg, (schema::Triple{10.0, -20.5, 30.0}));
  EXPECT_TRUE(f.c.extra_present);
  EXPECT_DOUBLE_EQ(f.c.extra_scale, 1.5);
}

TEST(ConfigLoader, AbsentKeysGetTheirDefaultAgainAndOptionalSectionIsAbsent) {
  Fixture f;
  f.load("gain_nm: 1\ncount: 5\nextra:\n  scale: 1\n");
  EXPECT_EQ(f.c.count, 5);
  f.load("gain_nm: 1\n");
  EXPECT_EQ(f.c.count, 3);
  EXPECT_FALSE(f.c.extra_present);
}

TEST(ConfigLoader, AllOrNothingOnError) {
  Fixture f;
  f.load("gain_nm: 1\ncount: 2\n");
  EXPECT_THROW(f.load("gain_nm: 9\ncount: 4\nmode: warp\n"), ConfigError);
  EXPECT_DOUBLE_EQ(f.c.gain_nm, 1.0);
  EXPECT_EQ(f.c.count, 2);
}

TEST(ConfigLoader, MessageNamesFileLineColumnKeyValueAndRange) {
  const ConfigError e = refusal("gain_nm: 1\ncount:   7\n");
  EXPECT_EQ(e.file(), "t.yaml");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.column(), 10u);
  EXPECT_EQ(e.key(), "count");
  EXPECT_STREQ(e.what(), "t.yaml:2:10: count: value 7 is out of range; allowed: integer in [1, 5]");
}

TEST(ConfigLoader, RequiredKeyOfAPresentOptionalSection) {
  const ConfigError e = refusal("gain_nm: 1\nextra:\n  scal: 1\n");
  EXPECT_EQ(e.key(), "extra.scal");
  EXPECT_NE(std::string(e.what()).find("did you mean 'scale'"), std::string::npos) << e.what();
  const ConfigError m = refusal("gain_nm: 1\nextra: {}\n");
  EXPECT_EQ(m.key(), "extra.scale");
  EXPECT_NE(std::string(m.what()).find("missing required key"), std::string::npos);
}

TEST(ConfigLoader, OrderingUsesDefaultsForAbsentKeys) {
  // high_s defaults to 2: low_s = 3 violates low < high although high_s is not in the file.
  const ConfigError e = refusal("gain_nm: 1\nlow_s: 3\n");
  EXPECT_EQ(e.key(), "low_s");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_NE(std::string(e.what()).find("must be less than high_s = 2 (min >= max)"),
            std::string::npos)
      << e.what();
  Fixture f;
  EXPECT_NO_THROW(f.load("gain_nm: 1\nlow_s: 0.5\nhigh_s: 0.6\n"));
}

TEST(ConfigLoader, NumbersAreStrict) {
  Fixture f;
  EXPECT_NO_THROW(f.load("gain_nm: +1.5e0\n"));
  EXPECT_DOUBLE_EQ(f.c.gain_nm, 1.5);
  EXPECT_NO_THROW(f.load("gain_nm: 10\ncount: 0x5\n"));
  EXPECT_EQ(f.c.count, 5);
  for (const char* bad : {"0x1p3", "1_0", "1,5", "--1", "1e", ".", "++1", "0b11"}) {
    EXPECT_NE(std::string(refusal(std::string("gain_nm: ") + bad + "\n").what())
                  .find("expected a real number"),
              std::string::npos)
        << bad;
  }
  for (const char* bad : {".nan", ".NaN", ".inf", "-.Inf", "+.INF", "nan", "inf", "1e400"}) {
    EXPECT_NE(
        std::string(refusal(std::string("gain_nm: ") + bad + "\n").what()).find("non-finite value"),
        std::string::npos)
        << bad;
  }
  EXPECT_NE(std::string(refusal("gain_nm: 1\ncount: 2.0\n").what()).find("no fraction"),
            std::string::npos);
  EXPECT_NE(
      std::string(refusal("gain_nm: 1\ncount: -9223372036854775809\n").what()).find("out of range"),
      std::string::npos);
}

TEST(ConfigLoader, BooleansOnlyTrueOrFalse) {
  Fixture f;
  f.load("gain_nm: 1\nflag: true\n");
  EXPECT_TRUE(f.c.flag);
  for (const char* bad : {"yes", "no", "on", "off", "True", "FALSE", "1", "y"}) {
    EXPECT_NE(std::string(refusal(std::string("gain_nm: 1\nflag: ") + bad + "\n").what())
                  .find("expected true or false"),
              std::string::npos)
        << bad;
  }
}

TEST(ConfigLoader, RefusesYamlFeaturesADeviceFileMustNotUse) {
  EXPECT_NE(std::string(refusal("gain_nm: &a 1\n").what()).find("anchors"), std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: !!float 1\n").what()).find("tags"), std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: 1\n<<: {count: 2}\n").what()).find("merge keys"),
            std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: 1\ngain_nm: 2\n").what())
                .find("duplicate key (first given on line 1)"),
            std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: 1\n---\ngain_nm: 2\n").what())
                .find("more than one YAML document"),
            std::string::npos);
}

TEST(ConfigLoader, SizeCapAndDepthCap) {
  std::string big = "gain_nm: 1\n";
  big += "# " + std::string(kMaxFileBytes, 'x') + "\n";
  const ConfigError e = refusal(big);
  EXPECT_NE(std::string(e.what()).find("file is too large"), std::string::npos) << e.what();

  std::string deep = "gain_nm: 1\nname: ";
  for (int i = 0; i < 5000; ++i) deep += "[";
  const ConfigError d = refusal(deep);
  EXPECT_NE(std::string(d.what()).find("nesting deeper than 16 levels"), std::string::npos)
      << d.what();
  std::string deep_maps = "gain_nm: 1\nname:";
  for (int i = 0; i < 3000; ++i) deep_maps += " {a:";
  EXPECT_NE(std::string(refusal(deep_maps).what()).find("nesting deeper"), std::string::npos);
}

TEST(ConfigLoader, EmptyAndBinaryText) {
  EXPECT_NE(std::string(refusal("").what()).find("file is empty (0 bytes)"), std::string::npos);
  EXPECT_NE(std::string(refusal("  \n# c\n").what()).find("file is empty"), std::string::npos);
  EXPECT_NE(std::string(refusal(std::string("gain_nm: 1\0", 11)).what()).find("NUL byte"),
            std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: 1 # \xc3\x28\n").what()).find("invalid UTF-8"),
            std::string::npos);
  EXPECT_NE(std::string(refusal("gain_nm: 1 # \xed\xa0\x80\n").what()).find("invalid UTF-8"),
            std::string::npos);  // a UTF-16 surrogate
  Fixture f;
  EXPECT_NO_THROW(f.load("\xEF\xBB\xBFgain_nm: 1 # caf\xc3\xa9 \xe2\x82\xac\n"));
}

TEST(ConfigLoader, LoadFileReportsMissingFile) {
  Fixture f;
  try {
    load_file("/nonexistent/hesa.yaml", f.root);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/hesa.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ConfigLoader, ToYamlRoundTrips) {
  Fixture a;
  a.load(
      "gain_nm: 0.1\nlow_s: 0.30000000000000004\nflag: true\nmode: slow\n"
      "name: \"a \\\"q\\\" b\"\nangles_deg: [1e-7, -180, 180]\nextra: {scale: 2}\n");
  const std::string text = to_yaml(a.root);
  Fixture b;
  b.load(text);
  EXPECT_EQ(to_yaml(b.root), text);
  EXPECT_EQ(b.c.gain_nm, 0.1);
  EXPECT_EQ(b.c.low_s, 0.30000000000000004);
  EXPECT_EQ(b.c.name, "a \"q\" b");
  EXPECT_EQ(b.c.mode, 1u);
  EXPECT_EQ(b.c.angles_deg, (schema::Triple{1e-7, -180.0, 180.0}));
  EXPECT_TRUE(b.c.extra_present);
}

TEST(Schema, UnitFromNameSuffix) {
  EXPECT_EQ(schema::unit_of("torque_max_nm"), "Nm");
  EXPECT_EQ(schema::unit_of("torque_rate_max_nm_s"), "Nm/s");
  EXPECT_EQ(schema::unit_of("hip_speed_limit_deg_s"), "deg/s");
  EXPECT_EQ(schema::unit_of("chip_disagreement_accel_m_s2"), "m/s^2");
  EXPECT_EQ(schema::unit_of("drive_temperature_limit_c"), "degC");
  EXPECT_EQ(schema::unit_of("ramp_time_s"), "s");
  EXPECT_EQ(schema::unit_of("rate_hz"), "Hz");
  EXPECT_EQ(schema::unit_of("gear_ratio"), "");
  EXPECT_EQ(schema::unit_of("chips"), "");
}

}  // namespace
}  // namespace hesa::config

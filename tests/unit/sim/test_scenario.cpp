// Scenario format, presets and the command timeline.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "common/units.hpp"
#include "sim/scenario.hpp"

namespace hesa::sim {
namespace {

TEST(SimScenario, ParsesSegmentsOptionsAndComments) {
  const Scenario s = parse_scenario(R"(# a comment
name my_walk
option mounting_error_max_deg=12 warm_up_c=5   # trailing comment
stand duration_s=4 weight_shift_m=0.03
walk duration_s=10 speed_m_s=1.3
turn duration_s=5 speed_m_s=1.0 turn_deg_s=-20
ramp duration_s=6 from_m_s=1.0 to_m_s=1.6

stop duration_s=2
)",
                                    "inline");
  EXPECT_EQ(s.name, "my_walk");
  ASSERT_EQ(s.segments.size(), 5u);
  EXPECT_DOUBLE_EQ(s.duration_s(), 27.0);
  EXPECT_EQ(s.options.mounting_error_max_deg.value(), 12.0);
  EXPECT_EQ(s.options.warm_up_c.value(), 5.0);
  EXPECT_FALSE(s.options.ambient_temperature_c.has_value());
  EXPECT_EQ(s.segments[0].activity, Activity::kStand);
  EXPECT_EQ(s.segments[0].weight_shift_m, 0.03);
  EXPECT_EQ(s.segments[2].turn_rate_deg_s, -20.0);
  EXPECT_EQ(s.segments[3].speed_start_m_s, 1.0);
  EXPECT_EQ(s.segments[3].speed_end_m_s, 1.6);
  EXPECT_EQ(s.segments[4].activity, Activity::kStand);
  EXPECT_EQ(s.segments[4].source_line, 9);
}

void expect_error(const char* text, const std::string& fragment) {
  try {
    parse_scenario(text, "bad.txt");
    FAIL() << "no error for: " << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SimScenario, RejectsMalformedLinesNamingFileLineAndKey) {
  expect_error("stand duration_s=2\nwalk duration_s=3", "bad.txt:2: 'walk' needs speed_m_s=");
  expect_error("jog duration_s=3", "bad.txt:1: unknown keyword 'jog'");
  expect_error("walk duration_s=3 speed_m_s=fast", "value of 'speed_m_s' is 'fast'");
  expect_error("walk duration_s=3 speed_m_s=9", "'speed_m_s' = 9 is out of range");
  expect_error("walk duration_s=3 speed_m_s=1 colour=red", "unknown key 'colour'");
  expect_error("stand duration_s", "'duration_s' is not key=value");
  expect_error("# nothing\n", "no segments");
  expect_error("turn duration_s=3 speed_m_s=1", "'turn' needs turn_deg_s=");
}

TEST(SimScenario, PresetsExistWithTheirDurations) {
  EXPECT_DOUBLE_EQ(preset_scenario("static_1h")->duration_s(), 3600.0);
  EXPECT_DOUBLE_EQ(preset_scenario("walk_10min")->duration_s(), 600.0);
  EXPECT_DOUBLE_EQ(preset_scenario("standing_60s_weight_shift")->duration_s(), 60.0);
  EXPECT_DOUBLE_EQ(preset_scenario("default_30s")->duration_s(), 30.0);
  EXPECT_FALSE(preset_scenario("nope").has_value());
  EXPECT_DOUBLE_EQ(preset_scenario("static_thermal_ramp")->duration_s(), 1200.0);
  EXPECT_EQ(preset_names().size(), 7u);
  const Scenario w = *preset_scenario("walk_10min");
  EXPECT_EQ(w.options.mounting_error_max_deg.value(), 15.0);
  EXPECT_GT(w.options.warm_up_c.value(), 0.0);
  double lo = 10, hi = 0;
  int stops = 0, turns = 0;
  for (const auto& s : w.segments) {
    if (s.activity == Activity::kWalk) {
      lo = std::min({lo, s.speed_start_m_s, s.speed_end_m_s});
      hi = std::max({hi, s.speed_start_m_s, s.speed_end_m_s});
      turns += s.turn_rate_deg_s != 0.0;
    } else {
      ++stops;
    }
  }
  EXPECT_EQ(lo, 0.6);
  EXPECT_EQ(hi, 1.6);
  EXPECT_GE(stops, 3);
  EXPECT_GE(turns, 3);
}

TEST(SimScenario, CommandTimelineInterpolatesRampsAndAlternatesWeightShift) {
  const Scenario s = parse_scenario(
      "stand duration_s=4 weight_shift_m=0.05 weight_shift_period_s=4\n"
      "ramp duration_s=10 from_m_s=1.0 to_m_s=1.5 turn_deg_s=10\n",
      "t");
  EXPECT_FALSE(command_at(s, 1.0).walk);
  EXPECT_EQ(command_at(s, 1.0).weight_shift_m, 0.05);
  EXPECT_EQ(command_at(s, 3.0).weight_shift_m, -0.05);
  EXPECT_TRUE(command_at(s, 4.0).walk);
  EXPECT_NEAR(command_at(s, 9.0).speed_m_s, 1.25, 1e-12);
  EXPECT_NEAR(command_at(s, 9.0).turn_rate_rad_s, deg_to_rad(10.0), 1e-12);
  // Past the end: the last activity continues, without turning.
  EXPECT_TRUE(command_at(s, 20.0).walk);
  EXPECT_NEAR(command_at(s, 20.0).speed_m_s, 1.5, 1e-12);
  EXPECT_EQ(command_at(s, 20.0).turn_rate_rad_s, 0.0);
}

TEST(SimScenario, ResolveTakesAPresetOrAFileAndNamesAMissingFile) {
  EXPECT_EQ(resolve_scenario("default_30s").name, "default_30s");
  try {
    resolve_scenario("/nonexistent/scenario.txt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.txt: cannot open"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("walk_10min"), std::string::npos);
  }
}

}  // namespace
}  // namespace hesa::sim

#include "sim/sim_config.hpp"

namespace hesa::sim {
namespace {

TEST(SimConfig, SchemaDefaultsEqualTheStructDefaults) {
  GeneratorConfig c;
  schema::Section root("sim", "generator");
  describe(root, c);
  const GeneratorConfig defaults;
  auto check = [](const schema::Section& s, const std::string& key, double expected) {
    const schema::Field* f = s.find_field(key);
    ASSERT_NE(f, nullptr) << key;
    ASSERT_TRUE(f->default_number || f->default_bool) << key;
    const double got = f->default_number ? *f->default_number : (*f->default_bool ? 1.0 : 0.0);
    EXPECT_EQ(got, expected) << key;
  };
  check(root, "rate_hz", defaults.rate_hz);
  const schema::Section* sensors = root.find_section("sensors");
  ASSERT_NE(sensors, nullptr);
  const SensorModelConfig& m = defaults.sensors;
  check(*sensors, "accel_range_g", m.accel_range_g);
  check(*sensors, "gyro_range_dps", m.gyro_range_dps);
  check(*sensors, "dual_chip", m.dual_chip ? 1.0 : 0.0);
  check(*sensors, "common_mode_share", m.common_mode_share);
  check(*sensors, "markov_reference_rate_hz", m.markov_reference_rate_hz);
  check(*sensors, "mounting_error_max_deg", m.mounting_error_max_deg);
  check(*sensors, "chip2_misalignment_max_deg", m.chip2_misalignment_max_deg);
  check(*sensors, "ambient_temperature_c", m.ambient_temperature_c);
  check(*sensors, "warm_up_c", m.warm_up_c);
  check(*sensors, "warm_up_time_constant_s", m.warm_up_time_constant_s);
  check(*sensors, "temperature_slope_spread", m.temperature_slope_spread);
  check(*sensors, "timestamp_jitter_std_us", m.timestamp_jitter_std_us);
  check(*sensors, "device_stagger_us", m.device_stagger_us);
  check(*sensors, "sample_loss_probability", m.sample_loss_probability);
  check(*sensors, "sample_loss_burst_mean", m.sample_loss_burst_mean);
  const schema::Section* plant = root.find_section("hip_plant");
  ASSERT_NE(plant, nullptr);
  const HipPlantConfig& p = defaults.wearer.hip_plant;
  check(*plant, "enabled", p.enabled ? 1.0 : 0.0);
  check(*plant, "stiffness_nm_per_rad", p.stiffness_nm_per_rad);
  check(*plant, "damping_nm_s_per_rad", p.damping_nm_s_per_rad);
  check(*plant, "thigh_inertia_kg_m2", p.thigh_inertia_kg_m2);
}

}  // namespace
}  // namespace hesa::sim

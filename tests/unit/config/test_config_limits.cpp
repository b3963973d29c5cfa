// SAFETY.md S37: limits cross-checked at load (drive model, wearer, each other) and looser-than-
// shipped values refused unless safety.engineering_override gives a reason; the same checks for
// a live strategy-parameter change.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/support/config_limits.hpp"
#include "apps/support/hesa_config.hpp"
#include "config/config_error.hpp"
#include "config/loader.hpp"
#include "drivers/can/actuator_config.hpp"
#include "gait/gait_phase.hpp"

namespace hesa {
namespace {

namespace fs = std::filesystem;
const std::string kDefaultFile = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// config/hesa.yaml with each `from` replaced by `to` (each must occur), written to a fresh file.
std::string variant(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read(kDefaultFile);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path dir = fs::temp_directory_path() / ("hesa-limits-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

/// The message of load_hesa_config()'s refusal, "" when it loads.
std::string refusal(const std::string& path) {
  try {
    (void)load_hesa_config(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return {};
}

const std::string kOverride =
    "  rejected_frames_limit_per_s: 10         # S29: more rejected CAN frames than this in 1 s "
    "latch a fault\n";
const std::string kOverrideLine =
    kOverride + "  engineering_override: \"bench test of the watchdogs, J. Doe\"\n";

TEST(ConfigLimits, S37_shipped_file_passes_every_cross_check) {
  EXPECT_EQ(refusal(kDefaultFile), "");
  EXPECT_EQ(refusal(std::string(HESA_SOURCE_DIR) + "/config/replay-tum-walk4.yaml"), "");
  EXPECT_EQ(override_notes(load_hesa_config(kDefaultFile)), "");
}

TEST(ConfigLimits, S37_torque_max_above_drive_peak_refused) {
  const std::string path = variant("torque60", {{"torque_max_nm: 12.0", "torque_max_nm: 60.0"}});
  const std::string m = refusal(path);
  EXPECT_NE(m.find(path + ":37:3: safety.torque_max_nm: 60 Nm"), std::string::npos) << m;
  EXPECT_NE(m.find("AK80-9, peak 18 Nm"), std::string::npos) << m;
  EXPECT_NE(m.find("at most 18"), std::string::npos) << m;
  // No override lifts it.
  const std::string with = variant(
      "torque60o", {{"torque_max_nm: 12.0", "torque_max_nm: 60.0"}, {kOverride, kOverrideLine}});
  EXPECT_NE(refusal(with).find("safety.torque_max_nm: 60 Nm is above the peak torque"),
            std::string::npos);
}

TEST(ConfigLimits, S37_torque_max_within_geared_drive_peak_accepted_with_override) {
  // 16 Nm <= 18 Nm but 1.15 x 16 = 18.4 Nm: the S2 check could never fire.
  EXPECT_NE(refusal(variant("torque16", {{"torque_max_nm: 12.0", "torque_max_nm: 16.0"},
                                         {kOverride, kOverrideLine}}))
                .find("safety.measured_torque_factor: 1.15 x safety.torque_max_nm 16 Nm"),
            std::string::npos);
  // 15 Nm: within the drive, looser than shipped: refused without, accepted with the override.
  EXPECT_NE(refusal(variant("torque15", {{"torque_max_nm: 12.0", "torque_max_nm: 15.0"}}))
                .find("safety.torque_max_nm: 15 is looser than the shipped default 12"),
            std::string::npos);
  EXPECT_EQ(refusal(variant("torque15o", {{"torque_max_nm: 12.0", "torque_max_nm: 15.0"},
                                          {kOverride, kOverrideLine}})),
            "");
}

TEST(ConfigLimits, S37_hip_speed_limit_above_geared_drive_speed_refused) {
  // An AK80-9 behind a 9:1 reduction: 50 rad/s / 9 = 318 deg/s at the hip, below 450 deg/s.
  const std::string path =
      variant("geared", {{"gear_ratio: 1.0 ", "gear_ratio: 9.0 "}, {kOverride, kOverrideLine}});
  const std::string m = refusal(path);
  EXPECT_NE(m.find("safety.hip_speed_limit_deg_s: 450 deg/s is above the velocity range of "
                   "actuators.left_hip"),
            std::string::npos)
      << m;
}

struct LooseCase {
  const char* name;
  std::string from;
  std::string to;
  std::string expected;
};

void expect_refused_then_accepted_with_override(const LooseCase& c) {
  const std::string m = refusal(variant(c.name, {{c.from, c.to}}));
  EXPECT_NE(m.find(c.expected), std::string::npos) << m;
  EXPECT_NE(m.find("safety.engineering_override"), std::string::npos) << m;
  const std::string with =
      variant(std::string(c.name) + "o", {{c.from, c.to}, {kOverride, kOverrideLine}});
  EXPECT_EQ(refusal(with), "");
  const std::string notes = override_notes(load_hesa_config(with));
  EXPECT_NE(notes.find("bench test of the watchdogs, J. Doe"), std::string::npos) << notes;
  EXPECT_NE(notes.find(c.expected.substr(0, c.expected.find(':'))), std::string::npos) << notes;
}

TEST(ConfigLimits, S37_stream_timeout_half_second_refused_without_override) {
  expect_refused_then_accepted_with_override(
      {"timeout", "stream_timeout_s: 0.02 ", "stream_timeout_s: 0.5 ",
       "safety.stream_timeout_s: 0.5 is looser than the shipped default 0.02"});
}

TEST(ConfigLimits, S37_phase_confidence_zero_refused_without_override) {
  expect_refused_then_accepted_with_override(
      {"confidence", "phase_confidence_min: 0.6 ", "phase_confidence_min: 0.0 ",
       "safety.phase_confidence_min: 0 is looser than the shipped default 0.6"});
}

TEST(ConfigLimits, S37_trunk_tilt_90_deg_refused_without_override) {
  expect_refused_then_accepted_with_override(
      {"tilt", "trunk_tilt_limit_deg: 25.0", "trunk_tilt_limit_deg: 90.0",
       "safety.trunk_tilt_limit_deg: 90 is looser than the shipped default 25"});
}

TEST(ConfigLimits, S37_drive_limit_160_c_refused_without_override) {
  expect_refused_then_accepted_with_override(
      {"hot", "drive_temperature_limit_c: 80.0", "drive_temperature_limit_c: 160.0",
       "safety.drive_temperature_limit_c: 160 is looser than the shipped default 80"});
}

TEST(ConfigLimits, S37_every_loose_key_named_and_override_notes_list_them) {
  const std::vector<std::pair<std::string, std::string>> loose = {
      {"stream_timeout_s: 0.02 ", "stream_timeout_s: 0.5 "},
      {"phase_confidence_min: 0.6 ", "phase_confidence_min: 0.0 "},
      {"trunk_tilt_limit_deg: 25.0", "trunk_tilt_limit_deg: 90.0"},
      {"drive_temperature_limit_c: 80.0", "drive_temperature_limit_c: 160.0"}};
  const std::string m = refusal(variant("loose", loose));
  EXPECT_NE(m.find("also looser: "), std::string::npos) << m;
  auto with = loose;
  with.emplace_back(kOverride, kOverrideLine);
  const std::string notes = override_notes(load_hesa_config(variant("looseo", with)));
  for (const char* key : {"safety.stream_timeout_s = 0.5 (shipped 0.02)",
                          "safety.phase_confidence_min = 0 (shipped 0.6)",
                          "safety.trunk_tilt_limit_deg = 90 (shipped 25)",
                          "safety.drive_temperature_limit_c = 160 (shipped 80)"}) {
    EXPECT_NE(notes.find(key), std::string::npos) << key << "\n" << notes;
  }
}

TEST(ConfigLimits, S37_strategy_peak_30_nm_per_kg_refused) {
  const std::string path =
      variant("peak30", {{"peak_torque: 0.08 ", "peak_torque: 30 "}, {kOverride, kOverrideLine}});
  const std::string m = refusal(path);
  EXPECT_NE(m.find("assist.hesa_phase.peak_torque: 30 Nm/kg x wearer.mass_kg 75 kg gives a "
                   "strategy peak of 2250 Nm, above safety.torque_max_nm = 12 Nm"),
            std::string::npos)
      << m;
  // Within the limit in Nm: 0.16 Nm/kg x 75 kg = 12 Nm passes; 0.17 x 75 = 12.75 Nm does not.
  EXPECT_EQ(refusal(variant("peak016", {{"peak_torque: 0.08 ", "peak_torque: 0.16 "}})), "");
  EXPECT_NE(refusal(variant("peak017", {{"peak_torque: 0.08 ", "peak_torque: 0.17 "}})), "");
}

TEST(ConfigLimits, S37_sign_check_torque_above_torque_max_refused) {
  const std::string m = refusal(variant("sign", {{"torque_max_nm: 12.0", "torque_max_nm: 0.8"},
                                                 {"peak_torque: 0.08 ", "peak_torque: 0.01 "}}));
  EXPECT_NE(m.find("safety.sign_check_torque_nm: 1 Nm is above safety.torque_max_nm = 0.8"),
            std::string::npos)
      << m;
}

TEST(ConfigLimits, S37_live_strategy_change_checked_against_the_same_limits) {
  const HesaConfig running = load_hesa_config(kDefaultFile);
  controller::AssistConfig next = running.cycle.assist;
  EXPECT_EQ(check_strategy_change(running, next), "");
  next.hesa_phase.peak_torque = {0.16};  // 12 Nm at 75 kg
  EXPECT_EQ(check_strategy_change(running, next), "");
  next.hesa_phase.peak_torque = {0.2};  // 15 Nm
  EXPECT_NE(check_strategy_change(running, next).find("above safety.torque_max_nm = 12 Nm"),
            std::string::npos);
  next.hesa_phase.peak_torque = {0.1};
  next.hesa_phase.second_harmonic_ratio = 1.0;  // the shape reaches 2 x peak = 15 Nm
  EXPECT_NE(check_strategy_change(running, next), "");
  next = running.cycle.assist;
  next.torque_unit = controller::TorqueUnit::kNm;
  next.hesa_phase.peak_torque = {0.08};  // 0.08 Nm: fine
  EXPECT_EQ(check_strategy_change(running, next), "");
  next.hesa_phase.peak_torque = {40.0};  // outside the schema's range, never loaded
  EXPECT_NE(check_strategy_change(running, next)
                .find("assist.hesa_phase.peak_torque = 40 is outside its allowed range [0, 30]"),
            std::string::npos)
      << check_strategy_change(running, next);
  next = running.cycle.assist;
  next.ramp_in_s = 0.1;  // S5
  EXPECT_NE(check_strategy_change(running, next), "");
  next = running.cycle.assist;
  next.strategy = controller::StrategyKind::kDelayedFeedback;
  next.delayed_feedback.gain = {1.0};  // 75 Nm
  EXPECT_NE(check_strategy_change(running, next).find("assist.delayed_feedback.gain"),
            std::string::npos);
}

TEST(ConfigLimits, S37_shipped_table_is_config_hesa_yaml_and_covers_every_safety_key) {
  const HesaConfig shipped = load_hesa_config(kDefaultFile);
  EXPECT_TRUE(looser_than_shipped(shipped.safety).empty());
  SafetyConfig copy = shipped.safety;
  schema::Section section("safety", "");
  describe(section, copy);
  std::size_t numeric = 0;
  for (const auto& f : section.fields()) {
    if (f.real == nullptr && f.integer == nullptr) continue;
    ++numeric;
    const double value = f.real ? *f.real : static_cast<double>(*f.integer);
    bool found = false;
    for (const auto& s : shipped_safety_values()) {
      if (f.key != s.key) continue;
      found = true;
      EXPECT_DOUBLE_EQ(s.value, value) << f.key;
    }
    EXPECT_TRUE(found) << f.key << " has no shipped value in config_limits.cpp";
  }
  EXPECT_EQ(numeric, shipped_safety_values().size());
  // Each direction: a step the looser way is looser, a step the other way is not.
  for (const auto& s : shipped_safety_values()) {
    for (auto& f : section.fields()) {
      if (f.key != s.key) continue;
      const double step = (s.looser == Looser::kHigher ? 1.0 : -1.0) * 0.01 * s.value;
      auto set = [&](double v) {
        if (f.real)
          *f.real = v;
        else
          *f.integer = static_cast<std::int64_t>(std::llround(v + (v > s.value ? 0.5 : -0.5)));
      };
      set(s.value + step);
      EXPECT_EQ(looser_than_shipped(copy).size(), 1u) << s.key;
      set(s.value - step);
      EXPECT_TRUE(looser_than_shipped(copy).empty()) << s.key;
      set(s.value);
    }
  }
}

TEST(ConfigLimits, S37_actuator_model_names_match_the_drive_table) {
  ASSERT_EQ(kActuatorModelNames.size(), can::kAkModelKeys.size());
  for (std::size_t i = 0; i < kActuatorModelNames.size(); ++i) {
    EXPECT_EQ(std::string(kActuatorModelNames[i]), std::string(can::kAkModelKeys[i]));
  }
  EXPECT_DOUBLE_EQ(drive_peak_torque_nm(load_hesa_config(kDefaultFile)), 18.0);
}

}  // namespace
}  // namespace hesa

namespace hesa {
namespace {

// The gait stride window: gait.events.stride_period_min_s / _max_s are the one place it is set;
// the oscillator's band and the range window are derived. A file written before (the
// oscillator's band and the range window given, within the window) still loads with its values;
// a given value that would reject strides the window accepts is refused, naming the key.
TEST(GaitLimits, DerivedFromTheStrideWindowAndOldKeysKeepWorking) {
  const HesaConfig shipped = load_hesa_config(kDefaultFile);
  EXPECT_DOUBLE_EQ(shipped.cycle.gait.events.stride_period_max_s, 4.0);
  const gait::GaitPhaseConfig derived = gait::with_derived_limits(shipped.cycle.gait);
  EXPECT_DOUBLE_EQ(derived.oscillator.min_frequency_hz, 0.25);
  EXPECT_DOUBLE_EQ(derived.oscillator.max_frequency_hz, 1.0 / 0.6);
  EXPECT_DOUBLE_EQ(derived.events.range_window_s, 4.0);

  const std::string window = "    stride_period_max_s: 4 ";
  // The keys of the earlier file format, with its 2.5 s window: loaded as given.
  const std::string old = variant(
      "gait_old_keys",
      {{window, "    stride_period_max_s: 2.5\n    range_window_s: 2.5 "},
       {"    initial_frequency_hz: 0.9",
        "    initial_frequency_hz: 0.9\n    min_frequency_hz: 0.3\n    max_frequency_hz: 2"}});
  EXPECT_EQ(refusal(old), "");
  const HesaConfig o = load_hesa_config(old);
  EXPECT_DOUBLE_EQ(o.cycle.gait.oscillator.min_frequency_hz, 0.3);
  EXPECT_DOUBLE_EQ(o.cycle.gait.events.range_window_s, 2.5);

  // Given, but narrower than the window: refused with the key and what to do.
  struct Case {
    std::string name;
    std::pair<std::string, std::string> edit;
    std::string key;
    std::string advice;
  };
  const std::vector<Case> cases = {
      {"gait_min_frequency",
       {"    initial_frequency_hz: 0.9",
        "    initial_frequency_hz: 0.9\n    min_frequency_hz: 0.3"},
       "gait.adaptive_oscillator.min_frequency_hz",
       "could not follow the slowest stride the gait events accept; remove the key"},
      {"gait_max_frequency",
       {"    initial_frequency_hz: 0.9",
        "    initial_frequency_hz: 0.9\n    max_frequency_hz: 1.5"},
       "gait.adaptive_oscillator.max_frequency_hz",
       "could not follow the fastest stride"},
      {"gait_range_window",
       {window, "    stride_period_max_s: 4\n    range_window_s: 2.5 "},
       "gait.events.range_window_s",
       "would not span the slowest accepted stride"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(variant(c.name, {c.edit}));
    EXPECT_NE(message.find(c.key), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.advice), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find("stride_period_max_s = 4 s"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace hesa

// A thermal calibration file named by a device file (devices.<name>.calibration_file): a good
// one loads; a missing file, a device not in the file, a missing or surplus coefficient, a chip
// missing or surplus are refused at load with a message that says what to do.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "config/config_error.hpp"
#include "estimation/thermal_model.hpp"
#include "tests/integration/estimation/thermal_readback_support.hpp"

namespace hesa {
namespace {

namespace fs = std::filesystem;
using test::device_file_with;
using test::temp_dir;
using test::write_text;

std::string calibration_text(const char* device = "torso", std::size_t chips = 2) {
  estimation::ThermalModelConfig c;
  c.enabled = true;
  for (auto& chip : c.chips) {
    chip.temperature_min_c = 20.0;
    chip.temperature_max_c = 45.0;
    chip.channels[3].c = {1e-7, -2e-6, 3e-4, 1e-3};
  }
  return std::string(device) + ":\n" + estimation::emit_thermal_yaml(c, nullptr, chips, "  ");
}

/// The message of the refusal of a device file pointing at `calib_text` (or at no file).
std::string refusal(const std::string& calib_text, int torso_chips = 2, bool write_calib = true) {
  const fs::path dir = temp_dir() / "bad";
  fs::create_directories(dir);
  fs::remove(dir / "c.yaml");
  if (write_calib) write_text(dir / "c.yaml", calib_text);
  write_text(dir / "hesa.yaml", device_file_with("    calibration_file: c.yaml\n", torso_chips));
  try {
    load_hesa_config((dir / "hesa.yaml").string());
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ThermalCalibrationReadback, AGoodFileLoadsAndEveryDefectIsRefusedWithWhatToDo) {
  EXPECT_EQ(refusal(calibration_text()), "(accepted)");
  EXPECT_EQ(refusal(calibration_text("torso", 1), 1), "(accepted)");

  std::string m = refusal("", 2, false);
  EXPECT_NE(m.find("c.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("hesa calibrate --thermal"), std::string::npos) << m;
  EXPECT_NE(m.find("devices.torso.calibration_file"), std::string::npos) << m;

  m = refusal(calibration_text("thigh_right"));
  EXPECT_NE(m.find("no calibration for device 'torso'"), std::string::npos) << m;
  EXPECT_NE(m.find("it calibrates: thigh_right"), std::string::npos) << m;

  m = refusal(calibration_text("pelvis"));
  EXPECT_NE(m.find("pelvis: unknown key"), std::string::npos) << m;

  std::string text = calibration_text();
  const auto c4 = text.find("      gyro_z_c4:");
  text.erase(c4, text.find('\n', c4) - c4 + 1);  // chip1's gyro_z_c4 gone: a cubic of 3 terms
  m = refusal(text);
  EXPECT_NE(m.find("torso.thermal.chip1.gyro_z_c4"), std::string::npos) << m;
  EXPECT_NE(m.find("missing required key"), std::string::npos) << m;

  text = calibration_text();
  text.insert(text.find("      gyro_z_c4:"), "      gyro_z_c5: 0\n");  // a quartic term
  m = refusal(text);
  EXPECT_NE(m.find("gyro_z_c5: unknown key"), std::string::npos) << m;

  m = refusal(calibration_text("torso", 1));
  EXPECT_NE(m.find("torso.thermal.chip2: missing"), std::string::npos) << m;
  EXPECT_NE(m.find("has 2 chips"), std::string::npos) << m;

  m = refusal(calibration_text("torso", 2), 1);
  EXPECT_NE(m.find("has 1 chip"), std::string::npos) << m;

  text = calibration_text();
  text.replace(text.find("chip2:"), 6, "chip3:");
  m = refusal(text);
  EXPECT_NE(m.find("chip3: unknown key"), std::string::npos) << m;
}

}  // namespace
}  // namespace hesa

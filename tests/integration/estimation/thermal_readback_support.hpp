// What the thermal-calibration read-back tests share: a scratch directory and the default
// device file with lines added under its torso device.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hesa::test {

inline std::filesystem::path temp_dir() {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / "hesa_estim_thermal_readback";
  std::filesystem::create_directories(d);
  return d;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

/// config/hesa.yaml with `extra` inserted under the torso device (and the torso's chip count).
inline std::string device_file_with(const std::string& extra, int torso_chips = 2) {
  std::string text = read_text(std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml");
  const std::string anchor = "  torso:\n";
  const auto at = text.find(anchor);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + anchor.size(), extra);
  if (torso_chips == 1) {
    const auto chips = text.find("    chips: 2", at);
    text.replace(chips, 12, "    chips: 1");
  }
  return text;
}

}  // namespace hesa::test

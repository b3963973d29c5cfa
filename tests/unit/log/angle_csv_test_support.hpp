// What the angle-file and phase-output reader tests share (test_angle_csv.cpp,
// test_phase_csv.cpp): the headers, a refused input with the exact error it must give, and
// scratch files in the temporary directory.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "drivers/log/angle_csv.hpp"

namespace hesa::log::test {

inline const std::string kAngleHeader = "t_s,hip_flexion_deg,hip_flexion_velocity_deg_s\n";
inline const std::string kPhaseHeader = "t_s,gait_phase,walking\n";
inline const std::string kExpectAngle = "'t_s,hip_flexion_deg,hip_flexion_velocity_deg_s'";
inline const std::string kExpectPhase = "'t_s,gait_phase,walking'";

/// One malformed input: the line and column the error must name and its exact what()
/// ("FILE:LINE: column N (name): message", file "in.csv").
struct Refused {
  const char* name;
  std::string text;
  std::size_t line;
  std::size_t column;
  std::string what;
};

inline void expect_refused(const Refused& c, const std::function<void(const std::string&)>& read) {
  SCOPED_TRACE(c.name);
  try {
    read(c.text);
    ADD_FAILURE() << c.name << ": accepted";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), "in.csv");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_EQ(std::string(e.what()), c.what);
    const std::string what = e.what();
    EXPECT_EQ(what.substr(what.size() - std::min(what.size(), e.message().size())), e.message());
  }
}

inline void read_angles(const std::string& text) {
  (void)read_angle_csv_from_string(text, "in.csv");
}
inline void read_phases(const std::string& text) {
  (void)read_phase_csv_from_string(text, "in.csv");
}

inline std::filesystem::path scratch(const char* name) {
  return std::filesystem::temp_directory_path() /
         ("hesa_test_angle_csv_" + std::to_string(::getpid()) + "_" + name);
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace hesa::log::test

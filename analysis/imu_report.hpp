// The files `hesa analyze` writes from a device characterisation (docs/analyze.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/imu_characterisation.hpp"

namespace hesa::analysis {

/// Where the characterised data came from, for the report's text.
struct ImuReportSource {
  std::string input;    ///< the static raw log
  std::string device;   ///< device name
  std::string thermal;  ///< the thermal log, empty if none
};

/// A number for the report: `precision` significant digits, "–" when not finite.
std::string num(double v, int precision = 4);

/// report.md in `dir`; `plots`: link the PNG plots; throws std::runtime_error on a write error.
void write_imu_report(const std::filesystem::path& dir, const ImuReportSource& source,
                      const analysis::DeviceSeries& series,
                      const analysis::DeviceCharacterisation& result,
                      const analysis::CharacterisationConfig& config,
                      const analysis::TemperatureCharacterisation* thermal, bool plots,
                      const std::vector<analysis::SuggestedParameter>& suggested);

/// The .dat files the plots read (Allan deviation, banded PSD, histogram, drift).
void write_imu_plot_data(const std::filesystem::path& dir,
                         const analysis::DeviceCharacterisation& result);

/// Whether a gnuplot executable is on PATH.
bool gnuplot_available();

/// plots.gp and the PNG plots, by two gnuplot processes side by side; throws
/// std::runtime_error when gnuplot is missing or fails.
void make_imu_plots(const std::filesystem::path& dir,
                    const analysis::DeviceCharacterisation& result);

}  // namespace hesa::analysis

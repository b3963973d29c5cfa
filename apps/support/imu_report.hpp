// The files `hesa analyze` writes from a device characterisation (docs/analyze.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "estimation/imu_characterisation.hpp"

namespace hesa::app {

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
                      const estimation::DeviceSeries& series,
                      const estimation::DeviceCharacterisation& result,
                      const estimation::CharacterisationConfig& config,
                      const estimation::TemperatureCharacterisation* thermal, bool plots,
                      const std::vector<estimation::SuggestedParameter>& suggested);

/// The .dat files the plots read (Allan deviation, banded PSD, histogram, drift).
void write_imu_plot_data(const std::filesystem::path& dir,
                         const estimation::DeviceCharacterisation& result);

/// Whether a gnuplot executable is on PATH.
bool gnuplot_available();

/// plots.gp and the PNG plots, by two gnuplot processes side by side; throws
/// std::runtime_error when gnuplot is missing or fails.
void make_imu_plots(const std::filesystem::path& dir,
                    const estimation::DeviceCharacterisation& result);

}  // namespace hesa::app

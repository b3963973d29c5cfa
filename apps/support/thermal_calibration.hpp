// `hesa calibrate --thermal`: fits the temperature polynomial (thesis eq. 2.4) per device, chip
// and channel from a static thermal-ramp raw log and writes CALIB.yaml. The logic lives here (in
// apps/support) so that a test can run it without the CLI.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/body.hpp"
#include "estimation/thermal_model.hpp"

namespace hesa::app {

struct ThermalCalibrationOptions {
  std::string input;   ///< raw-log v1 (raw or si units)
  std::string output;  ///< CALIB.yaml
  bool force = false;  ///< replace an existing output
  double reference_temperature_c = 25.0;
  double min_span_c = 3.0;
  double max_moving_share = 0.01;  ///< more moving samples than this share: not a static log
};

struct DeviceThermalResult {
  DeviceId device = DeviceId::kTorso;
  std::size_t chip_count = 1;
  std::array<estimation::ChipThermalFit, estimation::kChipCount> fits{};
  std::size_t moving_samples = 0;
};

struct ThermalCalibrationResult {
  std::vector<DeviceThermalResult> devices;
  std::string yaml;
};

/// Reads, checks (static, temperature span), fits, and writes options.output. Throws
/// std::runtime_error / hesa::log::FormatError / std::invalid_argument with file and reason.
ThermalCalibrationResult run_thermal_calibration(const ThermalCalibrationOptions& options);

/// Human-readable residual table (what the command prints).
std::string thermal_report(const ThermalCalibrationResult& result);

}  // namespace hesa::app

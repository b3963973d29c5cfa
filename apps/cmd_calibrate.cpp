// `hesa calibrate --thermal LOG.csv --output CALIB.yaml`: temperature compensation fit.
#include <cstdio>
#include <memory>

#include "apps/cli_checks.hpp"
#include "apps/command.hpp"
#include "apps/support/output_files.hpp"
#include "apps/support/thermal_calibration.hpp"

namespace hesa::app {
namespace {

void register_calibrate(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<ThermalCalibrationOptions>();
  CLI::App* cmd = root.add_subcommand(
      "calibrate",
      "fit temperature compensation (cubic per chip and axis) from a static thermal-ramp raw log");
  cmd->add_option("--thermal", o->input, "raw-log v1 recorded while the still device warms up")
      ->required();
  cmd->add_option("--output", o->output, "calibration file to write (YAML)")->required();
  cmd->add_flag("--force", o->force, "replace an existing output file");
  cmd->add_option("--reference-temperature-c", o->reference_temperature_c,
                  "temperature the polynomial is expanded about")
      ->capture_default_str()
      ->check(finite_range(-40.0, 85.0));
  cmd->add_option("--min-span-c", o->min_span_c, "smallest temperature ramp accepted")
      ->capture_default_str()
      ->check(finite_range(0.1, 125.0));
  commands.push_back({cmd, [o] {
                        check_outputs({o->input}, {o->output}, o->force);
                        const ThermalCalibrationResult r = run_thermal_calibration(*o);
                        const std::string report = thermal_report(r);
                        std::fwrite(report.data(), 1, report.size(), stdout);
                        std::printf("wrote %s\n", o->output.c_str());
                        return kExitOk;
                      }});
}

}  // namespace

HESA_REGISTER_COMMAND("calibrate", register_calibrate);

}  // namespace hesa::app

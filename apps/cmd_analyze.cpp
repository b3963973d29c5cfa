// `hesa analyze`: static characterisation of one yIMU device from a raw log (thesis
// 2.1.4–2.1.7, 2.5.1–2.5.5). The math is analysis/imu_characterisation.hpp; this file reads
// the log and runs it; analysis/imu_report.hpp writes the report, the plot data and the
// PNG plots. docs/analyze.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "analysis/imu_characterisation.hpp"
#include "analysis/imu_report.hpp"
#include "apps/command.hpp"
#include "apps/support/hesa_config.hpp"
#include "apps/support/output_files.hpp"
#include "drivers/log/raw_log.hpp"

namespace hesa::app {
namespace {

namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::string config;
  std::string input;
  std::string device;
  std::string output;
  std::string thermal;
  bool suggest_config = false;
  bool no_plots = false;
  bool force = false;
};

struct LoadedDevice {
  analysis::DeviceSeries series;
  log::RawLogHeader header;
};

LoadedDevice load_device(const std::string& path, DeviceId id, const ImuDeviceConfig& device) {
  LoadedDevice out;
  // Every row of every device is checked; only this device's samples are kept.
  log::RawLog raw = log::read_raw_log_parallel(path, id);
  out.header = std::move(raw.header);
  estimation::Mpu6050ConverterConfig conversion;
  conversion.accel_range_g = static_cast<double>(device.accel_range_g);
  conversion.gyro_range_dps = static_cast<double>(device.gyro_range_dps);
  if (out.header.units == SampleUnits::kRaw) {
    // The log's own ranges scale its register values; the device file must agree.
    if (*out.header.accel_range_g != device.accel_range_g ||
        *out.header.gyro_range_dps != device.gyro_range_dps) {
      throw std::runtime_error(
          path + ": the log was recorded at ±" + std::to_string(*out.header.accel_range_g) +
          " g / ±" + std::to_string(*out.header.gyro_range_dps) + " °/s but the device file has ±" +
          std::to_string(device.accel_range_g) + " g / ±" + std::to_string(device.gyro_range_dps) +
          " °/s for " + std::string(device_name(id)) + " (fix devices." +
          std::string(device_name(id)) + ".accel_range_g / gyro_range_dps)");
    }
  }
  const std::vector<DeviceSample>& samples = raw.samples;
  if (samples.empty()) {
    throw std::runtime_error(path + ": no sample of device '" + std::string(device_name(id)) +
                             "' (choose another --device)");
  }
  if (samples.front().has_chip2 != (device.chips == 2)) {
    throw std::runtime_error(path + ": device '" + std::string(device_name(id)) + "' has " +
                             (samples.front().has_chip2 ? "2 chips" : "1 chip") +
                             " in the log but devices." + std::string(device_name(id)) +
                             ".chips = " + std::to_string(device.chips));
  }
  estimation::DualChipFusionConfig fusion;
  fusion.chip2_rotation_xyz_deg = device.chip2_rotation_xyz_deg;
  out.series = analysis::build_device_series(samples, out.header.units, conversion, fusion);
  return out;
}

int run_analyze(const AnalyzeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const HesaConfig config = load_hesa_config(o.config);
  const auto id = device_from_name(o.device);
  if (!id) {
    std::fprintf(stderr,
                 "hesa analyze: --device '%s' is not a device name (torso, thigh_left, "
                 "thigh_right)\n",
                 o.device.c_str());
    return kExitUsage;
  }
  const ImuDeviceConfig& device = config.devices[*id];
  if (!device.present) {
    std::fprintf(stderr, "hesa analyze: %s has no devices.%s section\n", o.config.c_str(),
                 o.device.c_str());
    return kExitFailure;
  }
  if (!o.no_plots && !analysis::gnuplot_available()) {  // before the work, not after it
    throw std::runtime_error(
        "gnuplot not found on PATH: the PNG plots need it (Debian: apt-get install "
        "gnuplot-nox), or pass --no-plots for the report without plots");
  }
  const fs::path dir(o.output);
  prepare_output_directory(o.output, o.force);  // a report never mixes with an older one
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  // One progress line per phase (stderr), each said when the phase starts.
  const auto file_mb = [](const std::string& path) {
    std::error_code ec;
    const auto bytes = fs::file_size(path, ec);
    return ec ? std::string() : " (" + std::to_string((bytes + 500'000) / 1'000'000) + " MB)";
  };
  std::fprintf(stderr, "hesa analyze: reading %s%s, keeping %s ...\n", o.input.c_str(),
               file_mb(o.input).c_str(), o.device.c_str());
  const LoadedDevice dev = load_device(o.input, *id, device);
  const auto t_read = std::chrono::steady_clock::now();
  const std::size_t channels = analysis::kAnalysisChannelCount * (dev.series.has_chip2 ? 3 : 1);
  std::fprintf(stderr,
               "hesa analyze: read in %.2f s: %zu samples of %s at %.0f Hz; analysing %zu "
               "channels on %u threads ...\n",
               seconds(t0, t_read), dev.series.samples, o.device.c_str(), dev.series.rate_hz,
               channels, std::min<unsigned>(threads, static_cast<unsigned>(channels)));
  const analysis::CharacterisationConfig cfg;
  const analysis::DeviceCharacterisation result = analysis::characterise_device(dev.series, cfg);
  const auto t_analyse = std::chrono::steady_clock::now();
  std::fprintf(stderr, "hesa analyze: analysed in %.2f s; writing the report%s ...\n",
               seconds(t_read, t_analyse), o.no_plots ? "" : " and plots");
  std::unique_ptr<analysis::TemperatureCharacterisation> thermal;
  if (!o.thermal.empty()) {
    std::fprintf(stderr, "hesa analyze: reading the thermal log %s%s ...\n", o.thermal.c_str(),
                 file_mb(o.thermal).c_str());
    const LoadedDevice th = load_device(o.thermal, *id, device);
    try {
      thermal = std::make_unique<analysis::TemperatureCharacterisation>(
          analysis::characterise_temperature(th.series));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(o.thermal + ": " + e.what());
    }
  }
  std::vector<analysis::SuggestedParameter> suggested;
  if (o.suggest_config) suggested = analysis::suggest_parameters(result);
  const bool plots = !o.no_plots;
  if (plots) {
    analysis::write_imu_plot_data(dir, result);
    analysis::make_imu_plots(dir, result);
  }
  analysis::write_imu_report(dir, analysis::ImuReportSource{o.input, o.device, o.thermal},
                             dev.series, result, cfg, thermal.get(), plots, suggested);
  if (o.suggest_config) {
    std::ofstream y(dir / "suggested-config.yaml");
    y << "# hesa analyze --suggest-config: " << o.input << ", device " << o.device << "\n";
    std::string section;
    for (const auto& p : suggested) {
      const auto dot = p.key.find('.');
      const std::string sec = p.key.substr(0, dot);
      if (sec != section) {
        y << sec << ":\n";
        std::printf("%s:\n", sec.c_str());
        section = sec;
      }
      y << "  " << p.key.substr(dot + 1) << ": " << analysis::num(p.value, 3) << "  # " << p.why
        << "\n";
      std::printf("  %s: %s  # %s\n", p.key.substr(dot + 1).c_str(),
                  analysis::num(p.value, 3).c_str(), p.why.c_str());
    }
  }
  const auto t_end = std::chrono::steady_clock::now();
  std::fprintf(stderr,
               "hesa analyze: %s (%zu samples, %.0f Hz): read %.2f s, analysis %.2f s, "
               "report%s %.2f s; report %s\n",
               o.device.c_str(), dev.series.samples, dev.series.rate_hz, seconds(t0, t_read),
               seconds(t_read, t_analyse), plots ? " and plots" : "", seconds(t_analyse, t_end),
               (dir / "report.md").c_str());
  return kExitOk;
}

void register_analyze(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = root.add_subcommand(
      "analyze",
      "static IMU characterisation: Allan deviation, PSD, noise PDF, Markov drift, "
      "temperature (docs/analyze.md)");
  cmd->add_option("--config", o->config, "device file (config/hesa.yaml)")->required();
  cmd->add_option("--input", o->input, "static raw-log v1")->required();
  cmd->add_option("--device", o->device, "torso, thigh_left or thigh_right")->required();
  cmd->add_option("--output", o->output, "report directory (created)")->required();
  cmd->add_option("--thermal", o->thermal, "raw-log v1 recorded while heating/cooling (Table 2.2)");
  cmd->add_flag("--suggest-config", o->suggest_config,
                "print the filter and rest-detection parameters the measurements imply");
  cmd->add_flag("--no-plots", o->no_plots, "report without PNG plots (no gnuplot needed)");
  cmd->add_flag("--force", o->force, "write into an existing, non-empty --output directory");
  commands.push_back({cmd, [o] { return run_analyze(*o); }});
}

}  // namespace

HESA_REGISTER_COMMAND("analyze", register_analyze);

}  // namespace hesa::app

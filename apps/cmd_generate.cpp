// `hesa generate`: the synthetic yIMU generator (sim/) as a command. Writes raw-log v1 (raw
// register units) and the generator's truth file (docs/simulator.md).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "apps/cli_checks.hpp"
#include "apps/command.hpp"
#include "apps/support/output_files.hpp"
#include "drivers/log/raw_log.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"
#include "sim/truth_csv.hpp"

namespace hesa::app {
namespace {

struct GenerateOptions {
  std::string scenario;
  std::string output;
  std::string truth;
  std::uint64_t seed = 1;
  double rate_hz = 500.0;
  std::size_t truth_every = 1;
  bool single_chip = false;
  bool quiet = false;
  bool list = false;
  bool force = false;
  std::string print;
};

int run_generate(const GenerateOptions& o) {
  if (o.list) {
    for (const auto& name : sim::preset_names()) {
      const sim::Scenario s = *sim::preset_scenario(name);
      std::printf("%-28s %7.0f s  %zu segments\n", name.c_str(), s.duration_s(), s.segments.size());
    }
    return kExitOk;
  }
  if (!o.print.empty()) {
    const auto text = sim::preset_text(o.print);
    if (!text) {
      std::fprintf(stderr, "hesa generate: no preset named '%s' (see --list)\n", o.print.c_str());
      return kExitUsage;
    }
    std::fputs(text->c_str(), stdout);
    return kExitOk;
  }
  if (o.scenario.empty() || o.output.empty()) {
    std::fprintf(stderr, "hesa generate: --scenario and --output are required (or --list)\n");
    return kExitUsage;
  }
  check_outputs({o.scenario}, {o.output, o.truth}, o.force);
  const sim::Scenario scenario = sim::resolve_scenario(o.scenario);
  sim::GeneratorConfig config;
  config.rate_hz = o.rate_hz;
  config.sensors.dual_chip = !o.single_chip;
  sim::Generator generator(config, scenario, o.seed);

  // Both files are written under temporary names and renamed once complete.
  AtomicOutput raw_out(o.output);
  std::ofstream& raw_file = raw_out.stream();
  log::RawLogWriterConfig raw_config;
  raw_config.units = SampleUnits::kRaw;
  raw_config.accel_range_g = static_cast<int>(generator.config().sensors.accel_range_g);
  raw_config.gyro_range_dps = static_cast<int>(generator.config().sensors.gyro_range_dps);
  raw_config.metadata = {{"source", "hesa generate (synthetic, sim/)"},
                         {"scenario", scenario.name},
                         {"seed", std::to_string(o.seed)}};
  log::RawLogWriter raw(raw_file, raw_config);

  std::unique_ptr<AtomicOutput> truth_file;
  std::unique_ptr<sim::TruthCsvWriter> truth;
  if (!o.truth.empty()) {
    truth_file = std::make_unique<AtomicOutput>(o.truth);
    auto meta = sim::truth_metadata(generator, o.seed);
    meta.emplace_back("truth_every_ticks", std::to_string(o.truth_every));
    truth = std::make_unique<sim::TruthCsvWriter>(truth_file->stream(), meta);
  }

  const auto wall_start = std::chrono::steady_clock::now();
  const std::uint64_t total = generator.total_ticks();
  const auto report_every = std::max<std::uint64_t>(1, total / 20);
  std::uint64_t samples = 0;
  while (!generator.done()) {
    const sim::TickSamples& tick = generator.step();
    for (std::size_t i = 0; i < tick.count; ++i) raw.write(tick.samples[i]);
    samples += tick.count;
    if (truth && (generator.tick() - 1) % o.truth_every == 0) {
      truth->write(sim::make_truth_row(generator.stamp_ns(), generator.truth()));
    }
    if (!o.quiet && (generator.tick() % report_every == 0 || generator.done())) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      std::fprintf(stderr, "\rgenerate %s: %5.1f %%  %.0f / %.0f s simulated, %.1f s wall",
                   scenario.name.c_str(),
                   100.0 * static_cast<double>(generator.tick()) / static_cast<double>(total),
                   static_cast<double>(generator.tick()) / generator.config().rate_hz,
                   scenario.duration_s(), wall);
    }
  }
  raw.flush();
  raw_out.commit();
  if (truth) {
    truth->flush();
    truth_file->commit();
  }
  std::uint64_t lost = 0;
  for (std::size_t i = 0; i < kDeviceCount; ++i)
    lost += generator.sensor(static_cast<DeviceId>(i)).lost_count();
  if (!o.quiet) std::fputc('\n', stderr);
  std::printf("%s: %llu samples (%llu lost) from %s, seed %llu, %.0f Hz%s%s\n", o.output.c_str(),
              static_cast<unsigned long long>(samples), static_cast<unsigned long long>(lost),
              scenario.name.c_str(), static_cast<unsigned long long>(o.seed), o.rate_hz,
              truth ? "; truth " : "", truth ? o.truth.c_str() : "");
  return kExitOk;
}

void register_generate(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = root.add_subcommand(
      "generate", "synthetic yIMU raw log and truth from a scenario (sim/, docs/simulator.md)");
  cmd->add_option("--scenario", o->scenario, "a preset name (see --list) or a scenario file");
  cmd->add_option("--output", o->output, "raw-log v1 file to write (raw register units)");
  cmd->add_option("--truth", o->truth, "sim-truth v1 file to write");
  cmd->add_flag("--force", o->force,
                "replace existing output files (an output that is an input is always refused)");
  cmd->add_option("--seed", o->seed, "random seed (same seed, same files)")->capture_default_str();
  cmd->add_option("--rate-hz", o->rate_hz, "device sample rate")
      ->check(finite_range(50.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--truth-every", o->truth_every, "write every N-th tick to the truth file")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
      ->capture_default_str();
  cmd->add_flag("--single-chip", o->single_chip, "simulate single-chip devices (chip 2 empty)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_flag("--list", o->list, "list the built-in scenarios");
  cmd->add_option("--print", o->print, "print a built-in scenario in the file format");
  commands.push_back({cmd, [o] { return run_generate(*o); }});
}

}  // namespace

HESA_REGISTER_COMMAND("generate", register_generate);

}  // namespace hesa::app

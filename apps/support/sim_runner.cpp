#include "apps/support/sim_runner.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "apps/support/operator_script.hpp"
#include "apps/support/setup.hpp"
#include "apps/support/sim_plant.hpp"
#include "common/units.hpp"
#include "controller/cycle.hpp"
#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "drivers/can/bus.hpp"
#include "drivers/can/in_process_bus.hpp"
#include "drivers/log/event_log.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/replay_out.hpp"
#include "drivers/log/tick_log.hpp"
#include "sim/drive_dynamics.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace hesa {

namespace {

std::ofstream open_out(const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return f;
}

}  // namespace

SimResult run_sim(const HesaConfig& config, const SimOptions& options) {
  SimResult result;
  const sim::Scenario scenario =
      options.scenario_value ? *options.scenario_value : sim::resolve_scenario(options.scenario);

  // The controller, built as every shell builds it.
  const controller::CycleConfig cycle_config =
      make_cycle_config(config, SampleUnits::kRaw, std::nullopt, &result.notes);
  auto cycle = std::make_unique<controller::Cycle>(cycle_config);
  if (const std::string problem = cycle->config_problem(); !problem.empty()) {
    throw std::runtime_error("the controller refuses this config: " + problem);
  }
  const double dt_s = cycle_config.period_s;

  // The wearer, the yIMUs and the drives (apps/support/sim_plant.hpp).
  const ImuDeviceConfig& torso = config.devices[DeviceId::kTorso];
  auto plant = std::make_unique<SimPlant>(config, scenario, options.seed);
  can::ActuatorBus& actuators = plant->actuators();

  sim::FaultInjector injector(options.faults, static_cast<double>(torso.accel_range_g),
                              static_cast<double>(torso.gyro_range_dps), SampleUnits::kRaw);

  // Outputs.
  std::ofstream raw_file, tick_file, out_file, event_file;
  std::unique_ptr<log::RawLogWriter> raw_writer;
  std::unique_ptr<log::TickLogWriter> tick_writer;
  std::unique_ptr<log::ReplayOutWriter> out_writer;
  std::unique_ptr<log::EventLogWriter> event_writer;
  if (!options.raw_log_path.empty()) {
    raw_file = open_out(options.raw_log_path);
    log::RawLogWriterConfig rc;
    rc.units = SampleUnits::kRaw;
    rc.accel_range_g = static_cast<int>(torso.accel_range_g);
    rc.gyro_range_dps = static_cast<int>(torso.gyro_range_dps);
    rc.metadata = {{"source", "hesa sim, scenario " + scenario.name},
                   {"seed", std::to_string(options.seed)}};
    raw_writer = std::make_unique<log::RawLogWriter>(raw_file, rc);
  }
  if (!options.tick_log_path.empty()) {
    tick_file = open_out(options.tick_log_path);
    tick_writer = std::make_unique<log::TickLogWriter>(tick_file);
  }
  if (!options.replay_out_path.empty()) {
    out_file = open_out(options.replay_out_path);
    out_writer = std::make_unique<log::ReplayOutWriter>(out_file);
  }
  if (!options.event_log_path.empty()) {
    event_file = open_out(options.event_log_path);
    event_writer = std::make_unique<log::EventLogWriter>(event_file);
  }

  auto in = std::make_unique<TickInput>();
  auto out = std::make_unique<TickOutput>();
  const double total_s = options.stop_at_s > 0.0 ? options.stop_at_s
                                                 : scenario.duration_s() + options.extra_duration_s;
  const auto total_ticks = static_cast<std::uint64_t>(std::llround(total_s / dt_s));
  AssistOperator assist_operator(config.control.rate_hz);
  Mode last_mode = Mode::kBoot;
  bool drives_on = false;
  bool bus_off_sent = false;
  std::array<double, kSideCount> command{};
  double next_progress = 0.02;

  for (std::uint64_t k = 0; k < total_ticks; ++k) {
    const std::int64_t now_ns = plant->stamp_ns();
    const double t_s = static_cast<double>(k) * dt_s;
    const sim::HardwareFaults hw = injector.hardware(t_s);
    if (hw.bus_off && !bus_off_sent) {
      plant->inject_bus_off();
      bus_off_sent = true;
    }
    const sim::TickSamples& samples = plant->step(hw, dt_s);

    *in = TickInput{};
    in->stamp_ns = now_ns;
    for (std::size_t i = 0; i < samples.count; ++i) {
      DeviceSample sample = samples.samples[i];
      if (!config.devices.device[index(sample.device)].present) continue;
      if (!injector.apply_sample(sample, t_s)) continue;
      DeviceBatch& b = in->devices[index(sample.device)];
      if (b.count < kMaxSamplesPerTick) b.samples[b.count++] = sample;
      if (raw_writer) {
        try {
          raw_writer->write(sample);
        } catch (const std::invalid_argument& e) {
          // A timestamp-jump fault puts a device's samples out of time order: raw-log v1
          // cannot hold that, so the raw log (and its tick log) end here.
          result.notes +=
              "raw log and tick log end at t = " + std::to_string(t_s) + " s: " + e.what() + "\n";
          raw_writer->flush();
          raw_writer.reset();
          if (tick_writer) {
            tick_writer->flush();
            tick_writer.reset();
          }
        }
      }
    }
    actuators.feedback(in->actuators, now_ns);
    in->bus = actuators.state();
    in->op.link_alive = true;
    in->op.assist = options.assist && assist_operator.step(last_mode);
    in->op.reset = options.reset_at_s >= 0.0 && t_s >= options.reset_at_s &&
                   t_s < options.reset_at_s + dt_s;
    injector.apply_tick(*in, t_s);
    if (tick_writer) tick_writer->write(log::make_tick_record(*in));

    cycle->step(*in, *out);

    // Command stage.
    if (out->drives_enabled && !drives_on) actuators.enable_all(now_ns);
    if (!out->drives_enabled && drives_on) actuators.disable_all(now_ns);
    drives_on = out->drives_enabled;
    for (std::size_t s = 0; s < kSideCount; ++s) command[s] = out->legs[s].torque_command_nm;
    actuators.command(command, now_ns);

    // Bookkeeping and outputs.
    last_mode = out->mode;
    result.faults_seen.merge(out->faults);
    result.final_mode = out->mode;
    if (out->mode == Mode::kAssist) ++result.assist_ticks;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      result.peak_abs_torque_nm = std::max(result.peak_abs_torque_nm, std::abs(command[s]));
    }
    result.events += out->event_count;
    for (std::uint8_t e = 0; e < out->event_count; ++e) {
      if (out->events[e].kind == EventKind::kRefused && result.first_refusal.empty()) {
        const auto failures = cycle->pre_assist_failures();
        result.first_refusal = "at t = " + std::to_string(t_s) + " s:";
        for (std::size_t c = 0; c < safety::kPreAssistCheckCount; ++c) {
          if (failures.test(static_cast<safety::PreAssistCheck>(1u << c))) {
            result.first_refusal += " " + std::string(safety::kPreAssistCheckNames[c]);
          }
        }
      }
    }
    if (out_writer) out_writer->write(*out);
    if (event_writer) event_writer->write(*out);
    if (options.on_tick) options.on_tick(*out, plant->generator().truth());
    ++result.ticks;
    if (options.progress &&
        static_cast<double>(k + 1) / static_cast<double>(total_ticks) >= next_progress) {
      options.progress(static_cast<double>(k + 1) / static_cast<double>(total_ticks));
      next_progress += 0.02;
    }
  }
  result.duration_s = static_cast<double>(result.ticks) * dt_s;
  if (raw_writer) raw_writer->flush();
  if (tick_writer) tick_writer->flush();
  if (out_writer) out_writer->flush();
  if (event_writer) event_writer->flush();
  return result;
}

}  // namespace hesa

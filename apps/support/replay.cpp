#include "apps/support/replay.hpp"

#include <cerrno>
#include <deque>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "apps/support/operator_script.hpp"
#include "apps/support/setup.hpp"
#include "common/units.hpp"
#include "controller/cycle.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/replay_out.hpp"
#include "drivers/log/tick_log.hpp"

namespace hesa {

ReplaySummary run_replay(const HesaConfig& config, const std::string& input,
                         const std::string& output, const ReplayOptions& options) {
  log::RawLogReader reader;
  const log::RawLogHeader& header = reader.open(input);
  std::optional<RecordedRanges> recorded;
  if (header.accel_range_g && header.gyro_range_dps) {
    recorded = RecordedRanges{*header.accel_range_g, *header.gyro_range_dps};
  }
  ReplaySummary summary;
  const controller::CycleConfig cycle_config =
      make_cycle_config(config, header.units, recorded, &summary.notes);
  auto cycle = std::make_unique<controller::Cycle>(cycle_config);
  if (const std::string problem = cycle->config_problem(); !problem.empty()) {
    throw std::runtime_error("the controller refuses this config: " + problem);
  }

  std::ofstream out_file;
  std::unique_ptr<log::ReplayOutWriter> writer;
  if (!output.empty()) {
    out_file.open(output, std::ios::binary | std::ios::trunc);
    if (!out_file) {
      throw std::runtime_error("cannot write " + output + ": " + std::strerror(errno));
    }
    writer = std::make_unique<log::ReplayOutWriter>(out_file);
  }

  std::ifstream size_probe(input, std::ios::binary | std::ios::ate);
  const auto total_bytes = static_cast<double>(size_probe.tellg());
  double next_progress = 0.01;

  const auto period_ns = s_to_ns(cycle_config.period_s);
  auto in = std::make_unique<TickInput>();
  auto out = std::make_unique<TickOutput>();
  DeviceSample sample;
  bool have = reader.next(sample);
  if (!have) throw std::runtime_error(input + ": the log has no samples");
  std::int64_t tick_ns = sample.stamp_ns;
  std::array<double, kSideCount> last_command{};
  bool drives_enabled = false;
  AssistOperator assist_operator(config.control.rate_hz);
  Mode last_mode = Mode::kBoot;

  std::unique_ptr<log::TickLogReader> ticks;
  log::TickRecord record;
  std::array<std::deque<DeviceSample>, kDeviceCount> pending;
  if (!options.tick_log.empty()) {
    ticks = std::make_unique<log::TickLogReader>();
    ticks->open(options.tick_log);
  }

  while (ticks ? ticks->next(record) : have) {
    *in = TickInput{};
    if (ticks) {
      // The recorded tick: its time, its batches, its operator, bus and drives.
      in->stamp_ns = record.stamp_ns;
      in->op = record.op;
      in->bus = record.bus;
      in->previous_tick_overran = record.previous_tick_overran;
      in->actuators = record.actuators;
      // Each device's samples in log order; a device's sample that belongs to this tick may
      // come after a later-stamped sample of another device (raw-log v1 is in time order,
      // ticks take per-device counts), so read ahead into per-device queues.
      for (std::size_t d = 0; d < kDeviceCount; ++d) {
        DeviceBatch& batch = in->devices[d];
        while (pending[d].size() < record.batch_count[d]) {
          if (!have) {
            throw std::runtime_error(options.tick_log + ": tick at t_ns " +
                                     std::to_string(record.stamp_ns) + " takes more " +
                                     std::string(kDeviceNames[d]) + " samples than " + input +
                                     " holds: the two files are not from the same run");
          }
          pending[index(sample.device)].push_back(sample);
          if (pending[index(sample.device)].size() > 4096) {
            throw std::runtime_error(input + " line " + std::to_string(reader.line_number()) +
                                     ": more than 4096 samples of " +
                                     std::string(kDeviceNames[index(sample.device)]) +
                                     " ahead of the tick log: the two files are not from the "
                                     "same run");
          }
          have = reader.next(sample);
        }
        for (std::uint8_t k = 0; k < record.batch_count[d]; ++k) {
          batch.samples[batch.count++] = pending[d].front();
          pending[d].pop_front();
          ++summary.samples;
        }
      }
    }
    if (!ticks) in->stamp_ns = tick_ns;
    while (!ticks && have && sample.stamp_ns <= tick_ns) {
      DeviceBatch& batch = in->devices[index(sample.device)];
      if (batch.count < kMaxSamplesPerTick) {
        batch.samples[batch.count++] = sample;
      } else {
        ++batch.dropped;
        ++summary.dropped_samples;
      }
      ++summary.samples;
      have = reader.next(sample);
    }
    // Operator and drives.
    if (!ticks) in->op.link_alive = true;
    if (options.assist && !ticks) {
      in->op.assist = assist_operator.step(last_mode);
      for (std::size_t s = 0; s < kSideCount; ++s) {
        ActuatorFeedback& fb = in->actuators[s];
        fb.present = config.actuators.hip[s].present;
        if (!fb.present) continue;
        fb.fresh = true;
        fb.stamp_ns = tick_ns;
        fb.enabled = drives_enabled;
        fb.torque_nm = last_command[s];
        fb.temperature_c = 30.0;
      }
    }
    cycle->step(*in, *out);
    if (writer) writer->write(*out);
    if (options.on_tick) options.on_tick(*out);
    ++summary.ticks;
    summary.faults_seen.merge(out->faults);
    if (out->faults.any()) ++summary.fault_ticks;
    summary.final_mode = out->mode;
    last_mode = out->mode;
    drives_enabled = out->drives_enabled;
    for (std::size_t s = 0; s < kSideCount; ++s) last_command[s] = out->legs[s].torque_command_nm;
    tick_ns += period_ns;
    if (options.progress && total_bytes > 0) {
      const double done = static_cast<double>(reader.bytes_read()) / total_bytes;
      if (done >= next_progress) {
        options.progress(done);
        next_progress = done + 0.01;
      }
    }
  }
  if (writer) {
    writer->flush();
    out_file.flush();
    if (!out_file) throw std::runtime_error("writing " + output + " failed");
  }
  if (options.progress) options.progress(1.0);
  return summary;
}

}  // namespace hesa

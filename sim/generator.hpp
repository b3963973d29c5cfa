// The synthetic yIMU generator: a scenario drives the simulated wearer, each device samples its
// segment through the sensor model, one tick at a time (closed-loop use: step() takes the
// exoskeleton hip torques) or as a batch (generate()).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "common/body.hpp"
#include "common/imu_sample.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_model.hpp"
#include "sim/wearer.hpp"

namespace hesa::sim {

struct GeneratorConfig {
  double rate_hz = 500.0;                      ///< device sample rate = wearer tick rate
  std::int64_t start_time_ns = 1'000'000'000;  ///< host clock at tick 0
  WearerConfig wearer;
  SensorModelConfig sensors;
};

/// Applies a scenario's `option` lines on top of a config.
GeneratorConfig with_scenario_options(GeneratorConfig config, const ScenarioOptions& options);

/// The samples of one tick, in stamp order (lost samples are absent).
struct TickSamples {
  std::array<DeviceSample, kDeviceCount> samples{};
  std::size_t count = 0;
};

/// The compact per-tick truth (what the truth CSV holds).
struct TruthRow {
  std::int64_t t_ns = 0;
  bool walking = false;
  double speed_m_s = 0.0;
  double heading_rad = 0.0;
  std::array<LegTruth, kSideCount> legs{};
  std::array<Quat, kDeviceCount> segment_to_world{};
};
TruthRow make_truth_row(std::int64_t t_ns, const BodyTruth& truth) noexcept;

class Generator {
 public:
  /// The scenario's options are applied to `config` (with_scenario_options).
  Generator(const GeneratorConfig& config, Scenario scenario, std::uint64_t seed);

  /// true once the scenario's duration has been generated.
  bool done() const noexcept { return tick_ >= total_ticks_; }
  std::uint64_t tick() const noexcept { return tick_; }
  std::uint64_t total_ticks() const noexcept { return total_ticks_; }
  /// Host time of the current tick.
  std::int64_t stamp_ns() const noexcept;
  /// Moves the host clock of tick 0 (a live run starts it at the first deadline). Only before
  /// the first step.
  void set_start_time_ns(std::int64_t ns) noexcept { config_.start_time_ns = ns; }

  /// Advances one tick (1 / rate_hz) and samples every device. May be called past the end
  /// (the last segment continues). No heap allocation. // rt-safe
  const TickSamples& step(const std::array<double, kSideCount>& exo_hip_torque_nm = {}) noexcept;

  const BodyTruth& truth() const noexcept { return wearer_.truth(); }
  const TickSamples& samples() const noexcept { return samples_; }
  const Wearer& wearer() const noexcept { return wearer_; }
  const DeviceSensor& sensor(DeviceId id) const noexcept { return sensors_[index(id)]; }
  const GeneratorConfig& config() const noexcept { return config_; }
  const Scenario& scenario() const noexcept { return scenario_; }

 private:
  GeneratorConfig config_;
  Scenario scenario_;
  Wearer wearer_;
  std::array<DeviceSensor, kDeviceCount> sensors_;
  std::int64_t period_ns_;
  double dt_s_;
  std::uint64_t tick_ = 0;
  std::uint64_t total_ticks_;
  TickSamples samples_;
};

/// Batch: runs the whole scenario, calling on_sample for every sample (time order across
/// devices) and on_truth for every truth_every-th tick; progress(done_ticks, total_ticks) about
/// once per second of simulated time. Any callback may be empty.
struct GenerateCallbacks {
  std::function<void(const DeviceSample&)> on_sample;
  std::function<void(const TruthRow&)> on_truth;
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  std::size_t truth_every = 1;
};
void generate(const Scenario& scenario, const GeneratorConfig& config, std::uint64_t seed,
              const GenerateCallbacks& callbacks);

/// Batch into memory (tests, short scenarios).
struct GeneratedLog {
  std::vector<DeviceSample> samples;
  std::vector<TruthRow> truth;
  std::array<DeviceMounting, kDeviceCount> mountings{};
  GeneratorConfig config;  ///< with the scenario's options applied
};
GeneratedLog generate_log(const Scenario& scenario, const GeneratorConfig& config,
                          std::uint64_t seed, std::size_t truth_every = 1);

}  // namespace hesa::sim

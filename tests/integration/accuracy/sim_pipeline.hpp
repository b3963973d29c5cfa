// Shared driver of the accuracy tests: the sim/ generator's ticks through the estimation
// pipeline as the Cycle runs it (every sample of a tick into BodyEstimator::update_batch, then
// update(stamp) once), with the generator's truth of the same tick.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/body.hpp"
#include "common/tick.hpp"
#include "estimation/body_estimator.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace hesa::test {

struct SimPipelineOptions {
  std::string scenario = "walk_10min";
  std::uint64_t seed = 1;
  double rate_hz = 500.0;
  bool standing_calibration = true;  ///< else begin_walking_alignment()
};

/// Runs the whole scenario; `on_tick(truth, estimator, dt_s)` after every tick's update.
inline void run_sim_pipeline(
    const SimPipelineOptions& options, const estimation::BodyEstimatorConfig& config,
    const std::function<void(const sim::BodyTruth&, const estimation::BodyEstimator&, double)>&
        on_tick) {
  sim::GeneratorConfig gen_config;
  gen_config.rate_hz = options.rate_hz;
  auto gen = std::make_unique<sim::Generator>(gen_config, sim::resolve_scenario(options.scenario),
                                              options.seed);
  const std::array<estimation::DeviceCalibration, kDeviceCount> calibration{};
  auto body = std::make_unique<estimation::BodyEstimator>(
      config, calibration, std::array<bool, kDeviceCount>{true, true, true});
  if (options.standing_calibration) {
    body->begin_standing_calibration();
  } else {
    body->begin_walking_alignment();
  }
  auto in = std::make_unique<TickInput>();
  const double dt_s = 1.0 / options.rate_hz;
  while (!gen->done()) {
    const std::int64_t now_ns = gen->stamp_ns();
    const sim::TickSamples& samples = gen->step();
    for (auto& b : in->devices) b.count = 0;
    for (std::size_t i = 0; i < samples.count; ++i) {
      DeviceBatch& b = in->devices[index(samples.samples[i].device)];
      if (b.count < kMaxSamplesPerTick) b.samples[b.count++] = samples.samples[i];
    }
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      body->update_batch(static_cast<DeviceId>(d), in->devices[d], SampleUnits::kRaw);
    }
    body->update(now_ns);
    on_tick(gen->truth(), *body, dt_s);
  }
}

}  // namespace hesa::test

// The simulated wearer as the loop driver's sample source (`hesa sim`, `hesa run` with
// simulated devices). Each tick at time T steps the plant (apps/support/sim_plant.hpp) for every
// period that has ended by T and hands out the samples that have arrived by T: a sample that
// arrives after the tick (a device's stagger and jitter put it up to ~0.4 ms after its period
// boundary) waits for the next tick, so a tick never sees a sample from its own future. Faults
// are injected on the way (sim/fault_injection.hpp); a sample's arrival is its true time, so a
// sample whose stamp a fault corrupted still arrives when it would have.
#pragma once

#include <array>
#include <cstdint>

#include "apps/support/sim_plant.hpp"
#include "controller/runtime/loop_driver.hpp"
#include "sim/fault_injection.hpp"

namespace hesa {

class SimWearerSource final : public runtime::SampleSource {
 public:
  /// `injector` may be null. `present`: the devices the file configures (others are not
  /// handed out). `max_steps_per_tick` bounds the catch-up after missed periods of a live run;
  /// beyond it the simulated clock falls behind (counted in lagging_ticks()).
  SimWearerSource(SimPlant& plant, const std::array<bool, kDeviceCount>& present,
                  std::int64_t period_ns, sim::FaultInjector* injector = nullptr,
                  int max_steps_per_tick = 8) noexcept;

  /// Starts the simulated clock at `ns` (before the first tick).
  void start_at(std::int64_t ns) noexcept;
  void read(TickInput& in) noexcept override;
  std::uint64_t lagging_ticks() const noexcept { return lagging_ticks_; }

 private:
  struct Pending {
    DeviceSample sample;
    std::int64_t arrival_ns = 0;
  };
  static constexpr std::size_t kPendingMax = 4 * kDeviceCount;
  void hand_out(const DeviceSample& s, TickInput& in) noexcept;

  SimPlant& plant_;
  std::array<bool, kDeviceCount> present_;
  std::int64_t period_ns_;
  double dt_s_;
  sim::FaultInjector* injector_;
  int max_steps_;
  std::int64_t start_ns_;
  bool bus_off_sent_ = false;
  std::array<Pending, kPendingMax> pending_{};
  std::size_t pending_count_ = 0;
  std::uint64_t lagging_ticks_ = 0;
};

/// The tick-level faults (operator, timing, bus state) of a simulation (sim::FaultInjector).
class SimFaultHook final : public runtime::TickInputHook {
 public:
  SimFaultHook(sim::FaultInjector& injector, std::int64_t start_ns) noexcept
      : injector_(injector), start_ns_(start_ns) {}
  void adjust(TickInput& in) noexcept override {
    injector_.apply_tick(in, static_cast<double>(in.stamp_ns - start_ns_) * 1e-9);
  }

 private:
  sim::FaultInjector& injector_;
  std::int64_t start_ns_;
};

}  // namespace hesa

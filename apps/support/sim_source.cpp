#include "apps/support/sim_source.hpp"

namespace hesa {

SimWearerSource::SimWearerSource(SimPlant& plant, const std::array<bool, kDeviceCount>& present,
                                 std::int64_t period_ns, sim::FaultInjector* injector,
                                 int max_steps_per_tick) noexcept
    : plant_(plant),
      present_(present),
      period_ns_(period_ns),
      dt_s_(static_cast<double>(period_ns) * 1e-9),
      injector_(injector),
      max_steps_(max_steps_per_tick),
      start_ns_(plant.stamp_ns()) {}

void SimWearerSource::start_at(std::int64_t ns) noexcept {
  plant_.set_start_time_ns(ns);
  start_ns_ = ns;
}

void SimWearerSource::hand_out(const DeviceSample& s, TickInput& in) noexcept {
  DeviceBatch& b = in.devices[index(s.device)];
  if (b.count < kMaxSamplesPerTick) {
    b.samples[b.count++] = s;
  } else {
    ++b.dropped;
  }
}

void SimWearerSource::read(TickInput& in) noexcept {
  const std::int64_t now_ns = in.stamp_ns;
  // Samples of earlier steps that arrive by now, in arrival order.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pending_count_; ++i) {
    if (pending_[i].arrival_ns <= now_ns) {
      hand_out(pending_[i].sample, in);
    } else {
      pending_[kept++] = pending_[i];
    }
  }
  pending_count_ = kept;
  // Every period that has ended by now: the wearer moves, the yIMUs sample.
  int steps = 0;
  while (plant_.stamp_ns() + period_ns_ <= now_ns) {
    if (steps == max_steps_) {
      ++lagging_ticks_;
      break;
    }
    const double t_s = static_cast<double>(plant_.stamp_ns() - start_ns_) * 1e-9;
    const sim::HardwareFaults hw = injector_ ? injector_->hardware(t_s) : sim::HardwareFaults{};
    if (hw.bus_off && !bus_off_sent_) {
      plant_.inject_bus_off();
      bus_off_sent_ = true;
    }
    const sim::TickSamples& samples = plant_.step(hw, dt_s_);
    ++steps;
    for (std::size_t i = 0; i < samples.count; ++i) {
      DeviceSample sample = samples.samples[i];
      if (!present_[index(sample.device)]) continue;
      const std::int64_t arrival_ns = sample.stamp_ns;
      if (injector_ != nullptr && !injector_->apply_sample(sample, t_s)) continue;
      if (arrival_ns <= now_ns) {
        hand_out(sample, in);
      } else if (pending_count_ < kPendingMax) {
        pending_[pending_count_++] = {sample, arrival_ns};
      } else {
        ++in.devices[index(sample.device)].dropped;
      }
    }
  }
}

}  // namespace hesa

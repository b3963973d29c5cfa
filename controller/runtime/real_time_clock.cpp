#include "controller/runtime/real_time_clock.hpp"

namespace hesa::runtime {

RealTimeClock::RealTimeClock(std::int64_t period_ns)
    : clock_(period_ns),
      wake_(std::make_unique<LatencyHistogram>()),
      step_(std::make_unique<LatencyHistogram>()),
      frame_(std::make_unique<LatencyHistogram>()) {}

bool RealTimeClock::next(TickTime& t) noexcept {
  const std::int64_t end_late = monotonic_ns() - clock_.deadline_ns();
  const bool overran = end_late > 0;
  std::int64_t missed = 0;
  const std::int64_t late = clock_.wait(missed);
  woke_ns_ = monotonic_ns();
  wake_->add(late);
  missed_periods_ += static_cast<std::uint64_t>(missed);
  if (overran) {
    ++stats_.overruns;
    if (record_count_ < kOverrunRecords) {
      OverrunRecord& r = records_[record_count_++];
      r.tick = ticks_;  // the index of the tick about to run
      r.previous_wake_late_us = static_cast<double>(previous_late_ns_) / 1e3;
      r.previous_step_us = static_cast<double>(previous_step_ns_) / 1e3;
      r.previous_end_late_us = static_cast<double>(end_late) / 1e3;
    }
  }
  previous_late_ns_ = late;
  t.now_ns = woke_ns_;
  t.previous_overran = overran;
  return true;
}

void RealTimeClock::commands_sent() noexcept { frame_->add(monotonic_ns() - woke_ns_); }

void RealTimeClock::tick_done() noexcept {
  previous_step_ns_ = monotonic_ns() - woke_ns_;
  step_->add(previous_step_ns_);
  ++ticks_;
  stats_.step_time_max_us = step_->max_us();
  stats_.wake_latency_max_us = wake_->max_us();
  if ((ticks_ & 511u) == 0) stats_.wake_latency_median_us = wake_->percentile_us(0.5);
}

}  // namespace hesa::runtime

// The clock of a live run: wakes at absolute multiples of the period (PeriodicClock), stamps
// each tick with the monotonic time it woke at, flags a tick whose predecessor ended after its
// deadline (S11), and keeps the loop's timing statistics without allocating.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "controller/runtime/loop_driver.hpp"
#include "controller/runtime/realtime.hpp"

namespace hesa::runtime {

/// One overrun (S11) and what the tick before it spent: attribution of the late deadline.
struct OverrunRecord {
  std::uint64_t tick = 0;            ///< the tick that saw previous_tick_overran
  double previous_wake_late_us = 0;  ///< how late the previous tick woke
  double previous_step_us = 0;       ///< how long the previous tick took
  double previous_end_late_us = 0;   ///< how far past its deadline the previous tick ended
};
inline constexpr std::size_t kOverrunRecords = 16;

/// The figures a live run publishes with its state (rt/hesa/state's loop statistics).
struct LoopStats {
  std::uint64_t overruns = 0;
  double step_time_max_us = 0.0;
  double wake_latency_max_us = 0.0;
  double wake_latency_median_us = 0.0;  ///< refreshed every 512 ticks
};

class RealTimeClock final : public TickClock {
 public:
  explicit RealTimeClock(std::int64_t period_ns);
  /// The first tick's deadline (monotonic ns).
  void start(std::int64_t first_deadline_ns) noexcept { clock_.start(first_deadline_ns); }

  /// Sleeps until the next deadline; never ends. rt-safe.
  bool next(TickTime& t) noexcept override;
  void commands_sent() noexcept override;
  void tick_done() noexcept override;

  const LoopStats& stats() const noexcept { return stats_; }
  /// Ticks run, which is also the number of sleeps (one per tick).
  std::uint64_t ticks() const noexcept { return ticks_; }
  std::uint64_t missed_periods() const noexcept { return missed_periods_; }
  const std::array<OverrunRecord, kOverrunRecords>& overrun_records() const noexcept {
    return records_;
  }
  std::size_t overrun_record_count() const noexcept { return record_count_; }
  /// Wake-up lateness, tick duration, and wake-up to the commands handed to the sink.
  const LatencyHistogram& wake() const noexcept { return *wake_; }
  const LatencyHistogram& step() const noexcept { return *step_; }
  const LatencyHistogram& frame() const noexcept { return *frame_; }

 private:
  PeriodicClock clock_;
  std::unique_ptr<LatencyHistogram> wake_, step_, frame_;
  LoopStats stats_;
  std::array<OverrunRecord, kOverrunRecords> records_{};
  std::size_t record_count_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t missed_periods_ = 0;
  std::int64_t woke_ns_ = 0;
  std::int64_t previous_late_ns_ = 0;
  std::int64_t previous_step_ns_ = 0;
};

}  // namespace hesa::runtime

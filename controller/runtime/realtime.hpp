// The real-time side of the control thread (the one part of controller/ that uses Linux):
// scheduling policy, memory locking, CPU affinity, an absolute-time periodic clock and the
// loop's timing statistics. Nothing here allocates after construction.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace hesa::runtime {

struct RealtimeConfig {
  bool fifo = true;         ///< SCHED_FIFO when permitted
  int fifo_priority = 80;   ///< 1..99
  bool lock_memory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) when permitted
  int cpu = -1;             ///< pin the control thread to this CPU; -1: no affinity
};

/// What the calling thread actually got; `notes` says what was refused and why.
struct RealtimeReport {
  bool fifo = false;
  bool memory_locked = false;
  bool affinity = false;
  std::string notes;
};

/// Applies `config` to the calling thread (start-up only, not rt-safe). Never throws: a refused
/// request is reported, and the caller says so at start.
RealtimeReport apply_realtime(const RealtimeConfig& config);

/// Monotonic clock, ns.
std::int64_t monotonic_ns() noexcept;

/// Wakes at absolute multiples of the period on CLOCK_MONOTONIC (clock_nanosleep with
/// TIMER_ABSTIME), so lateness never accumulates.
class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) noexcept : period_ns_(period_ns) {}
  void start(std::int64_t first_deadline_ns) noexcept { next_ns_ = first_deadline_ns; }
  /// rt-safe. Sleeps until the next deadline; returns how late the wake-up was (ns, ≥ 0). When
  /// that deadline had already passed (the previous tick overran), skips to the next future
  /// deadline (never a catch-up tick that starts late) and reports the number of skipped
  /// releases in `missed` (≥ 1).
  std::int64_t wait(std::int64_t& missed) noexcept;
  std::int64_t deadline_ns() const noexcept { return next_ns_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
};

/// Fixed-size latency histogram (1 µs bins up to 10 ms, then one overflow bin) with exact
/// maximum: median, p99, p99.9 without storing samples. rt-safe to add.
class LatencyHistogram {
 public:
  static constexpr int kBins = 10000;
  void add(std::int64_t ns) noexcept;
  double percentile_us(double p) const noexcept;
  double max_us() const noexcept { return static_cast<double>(max_ns_) / 1000.0; }
  std::uint64_t count() const noexcept { return count_; }
  void clear() noexcept;

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace hesa::runtime

#include "controller/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace hesa::runtime {

RealtimeReport apply_realtime(const RealtimeConfig& config) {
  RealtimeReport r;
  auto note = [&r](const std::string& s) {
    if (!r.notes.empty()) r.notes += "; ";
    r.notes += s;
  };
  if (config.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      note(std::string("mlockall refused (") + std::strerror(errno) +
           "): page faults may delay ticks");
    }
  }
  if (config.fifo) {
    sched_param param{};
    param.sched_priority = std::clamp(config.fifo_priority, 1, 99);
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (rc == 0) {
      r.fifo = true;
    } else {
      note(std::string("SCHED_FIFO refused (") + std::strerror(rc) +
           "): running under the default scheduler");
    }
  }
  if (config.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(config.cpu), &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      r.affinity = true;
    } else {
      note("CPU affinity " + std::to_string(config.cpu) + " refused (" + std::strerror(rc) + ")");
    }
  }
  return r;
}

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t PeriodicClock::wait(std::int64_t& missed) noexcept {
  missed = 0;
  std::int64_t now = monotonic_ns();
  if (now > next_ns_) {
    // The previous tick ended after this tick's release (an overrun, S11): release at the next
    // future period boundary instead of running this tick late. A catch-up tick would start up to
    // a period late and could end past its own deadline too, so that one late wake-up would count
    // as two consecutive overruns; skipped releases are counted in `missed`.
    missed = (now - next_ns_) / period_ns_ + 1;
    next_ns_ += missed * period_ns_;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ns_ / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(next_ns_ % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  now = monotonic_ns();
  const std::int64_t late = std::max<std::int64_t>(0, now - next_ns_);
  next_ns_ += period_ns_;
  return late;
}

void LatencyHistogram::add(std::int64_t ns) noexcept {
  const std::int64_t us = std::max<std::int64_t>(0, ns / 1000);
  const auto bin = static_cast<std::size_t>(std::min<std::int64_t>(us, kBins));
  ++bins_[bin];
  ++count_;
  max_ns_ = std::max(max_ns_, ns);
}

double LatencyHistogram::percentile_us(double p) const noexcept {
  if (count_ == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(p * static_cast<double>(count_ - 1));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen > target) return static_cast<double>(i) + 0.5;
  }
  return max_us();
}

void LatencyHistogram::clear() noexcept {
  bins_.fill(0);
  count_ = 0;
  max_ns_ = 0;
}

}  // namespace hesa::runtime

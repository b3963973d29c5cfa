// Wake-up latency of PeriodicClock at the control rate, with and without SCHED_FIFO, in one run
// so the two are compared under the same machine load. Usage:
//   bench_wakeup [seconds_per_mode=60] [rate_hz=1000]
#include <cstdio>
#include <cstdlib>

#include "controller/runtime/realtime.hpp"

using namespace hesa::runtime;

namespace {
void run(const char* label, bool fifo, double seconds, double rate_hz) {
  RealtimeConfig rc;
  rc.fifo = fifo;
  rc.lock_memory = true;
  // SCHED_OTHER runs first, so the thread still has the default policy then.
  const RealtimeReport rep = apply_realtime(rc);
  const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
  PeriodicClock clock(period);
  LatencyHistogram h;
  std::int64_t overruns = 0;
  clock.start(monotonic_ns() + period);
  const auto ticks = static_cast<long>(seconds * rate_hz);
  for (long i = 0; i < ticks; ++i) {
    std::int64_t missed = 0;
    h.add(clock.wait(missed));
    overruns += missed;
  }
  std::printf("%-14s fifo=%d ticks=%llu median=%.1fus p99=%.1fus p99.9=%.1fus max=%.1fus "
              "missed_periods=%lld %s\n",
              label, fifo && rep.fifo, static_cast<unsigned long long>(h.count()),
              h.percentile_us(0.5), h.percentile_us(0.99), h.percentile_us(0.999), h.max_us(),
              static_cast<long long>(overruns), rep.notes.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  std::printf("wake-up latency, %.0f s per mode at %.0f Hz\n", seconds, rate);
  run("SCHED_OTHER", false, seconds, rate);
  run("SCHED_FIFO", true, seconds, rate);
  return 0;
}

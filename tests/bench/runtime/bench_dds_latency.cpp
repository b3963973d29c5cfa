// DDS one-way latency of the telemetry state topic at the control rate, across two processes
// (fork: the child subscribes, the parent publishes), default transport (SHM + 127.0.0.1).
// Latency = CLOCK_MONOTONIC at take() in the subscriber − the stamp written just before
// publish() (the same clock in both processes). Usage:
//   bench_dds_latency [seconds=30] [rate_hz=500] [domain=160]
// Run it inside `unshare -n` (ip link set lo up) to be sure nothing leaves the machine.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "common/tick.hpp"
#include "controller/runtime/realtime.hpp"
#include "drivers/dds/generated/ExoState.h"
#include "drivers/dds/telemetry.hpp"

using namespace hesa;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const double rate_hz = argc > 2 ? std::atof(argv[2]) : 500.0;
  const auto domain = static_cast<std::uint32_t>(argc > 3 ? std::atoi(argv[3]) : 160);
  const auto count = static_cast<std::uint64_t>(seconds * rate_hz);
  dds::ParticipantConfig pc;
  pc.domain_id = domain;
  const pid_t child = fork();
  if (child == 0) {
    pc.name = "bench_sub";
    dds::TelemetrySubscriber sub(pc);
    runtime::LatencyHistogram h;
    msg::ExoState s;
    std::uint64_t received = 0, last = 0, out_of_order = 0;
    while (sub.take_state(s, 5000)) {
      const std::int64_t now = runtime::monotonic_ns();
      if (s.tick() == 0) continue;  // warm-up sample
      h.add(now - s.stamp_ns());
      if (received > 0 && s.tick() <= last) ++out_of_order;
      last = s.tick();
      ++received;
      if (s.tick() >= count) break;
    }
    std::printf(
        "DDS one-way latency at %.0f Hz over %.0f s: received %llu of %llu, out of order "
        "%llu, median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n",
        rate_hz, seconds, static_cast<unsigned long long>(received),
        static_cast<unsigned long long>(count), static_cast<unsigned long long>(out_of_order),
        h.percentile_us(0.5), h.percentile_us(0.99), h.percentile_us(0.999), h.max_us());
    std::fflush(stdout);
    _exit(received > 0 ? 0 : 1);
  }
  pc.name = "bench_pub";
  dds::TelemetryPublisher pub(pc);
  for (int i = 0; i < 10000 && pub.matched_state_readers() == 0; ++i) usleep(1000);
  usleep(200000);
  TickOutput tick;
  dds::LoopStatsValues loop;
  pub.publish(tick, loop);  // tick 0: warm-up
  const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
  runtime::PeriodicClock clock(period);
  clock.start(runtime::monotonic_ns() + period);
  for (std::uint64_t k = 1; k <= count; ++k) {
    std::int64_t missed = 0;
    clock.wait(missed);
    tick.tick = k;
    tick.stamp_ns = runtime::monotonic_ns();
    pub.publish(tick, loop);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

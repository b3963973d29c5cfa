// PeriodicClock (controller/runtime): absolute deadlines on CLOCK_MONOTONIC, and after an overrun
// a release at the next future period boundary, never a catch-up tick that starts late. The
// periods are long (100 ms) so that the assertions hold on a loaded VM: nothing here asserts a
// latency, only which deadline the clock chose.
#include <gtest/gtest.h>

#include <cstdint>

#include "controller/runtime/realtime.hpp"

namespace hesa::runtime {
namespace {

constexpr std::int64_t kPeriodNs = 100'000'000;

TEST(PeriodicClock, OnTimeWaitSleepsToTheDeadlineWithoutSkipping) {
  PeriodicClock clock(kPeriodNs);
  const std::int64_t first = monotonic_ns() + kPeriodNs / 2;
  clock.start(first);
  std::int64_t missed = -1;
  clock.wait(missed);
  EXPECT_GE(monotonic_ns(), first);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(clock.deadline_ns(), first + kPeriodNs);
}

TEST(PeriodicClock, OverrunShorterThanAPeriodSkipsToTheNextFutureBoundary) {
  // The previous tick ended 30 ms after this tick's release: the release is skipped (missed 1)
  // and the tick runs at the next boundary, 70 ms later, with a whole period ahead of it.
  PeriodicClock clock(kPeriodNs);
  const std::int64_t release = monotonic_ns() - 30'000'000;
  clock.start(release);
  std::int64_t missed = -1;
  clock.wait(missed);
  const std::int64_t woke = monotonic_ns();
  EXPECT_EQ(missed, 1);
  EXPECT_GE(woke, release + kPeriodNs);
  EXPECT_EQ(clock.deadline_ns(), release + 2 * kPeriodNs);
}

TEST(PeriodicClock, LongStallSkipsEveryPassedRelease) {
  // 5.5 periods late: releases 0..5 have passed; the tick runs at release 6.
  PeriodicClock clock(kPeriodNs);
  const std::int64_t release = monotonic_ns() - 5 * kPeriodNs - kPeriodNs / 2;
  clock.start(release);
  std::int64_t missed = -1;
  clock.wait(missed);
  EXPECT_EQ(missed, 6);
  EXPECT_GE(monotonic_ns(), release + 6 * kPeriodNs);
  EXPECT_EQ(clock.deadline_ns(), release + 7 * kPeriodNs);
}

}  // namespace
}  // namespace hesa::runtime

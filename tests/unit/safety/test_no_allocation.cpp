// The supervisor's tick path never allocates (DESIGN.md: no heap on the control thread).
// This binary replaces the global operator new (tests/support/allocation_counter.hpp) to count
// allocations around step().
#include <gtest/gtest.h>

#include "harness.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hesa::safety::testing {
namespace {

TEST(Supervisor, step_does_not_allocate_over_1e5_ticks_with_faults_and_resets) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  const hesa::test::AllocationCounter allocations;
  for (int i = 0; i < 100'000; ++i) {
    // Cycle through nominal assist, a fault, a reset, calibration and re-entry.
    const int phase = i % 5000;
    h.raw.op.emergency_stop = phase == 1000;
    h.raw.op.reset = phase == 1100;
    h.raw.op.assist = phase < 1500 || phase > 1600;
    h.legs[0].torque_desired_nm = phase < 3000 ? 8.0 : -20.0;
    h.step();
  }
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_GT(h.sup.state().events_total, 0u);
  EXPECT_EQ(h.out.mode, Mode::kAssist);  // the loop really went round fault → assist
}

}  // namespace
}  // namespace hesa::safety::testing

// After start-up the control thread's loop body (the loop driver's tick: simulated wearer and
// drives, the Cycle, the command stage, the snapshot push) makes no heap allocation. Counted
// with the replaced global operator new of tests/support/allocation_counter.hpp over many ticks
// in simulated time (no clock, no threads).
#include <gtest/gtest.h>

#include "apps/support/hesa_config.hpp"
#include "apps/support/runner.hpp"
#include "tests/support/allocation_counter.hpp"

TEST(RunLoop, TickMakesNoHeapAllocationAfterStartUp) {
  const hesa::HesaConfig config = hesa::load_hesa_config(HESA_SOURCE_DIR "/config/hesa.yaml");
  hesa::RunOptions options;
  options.config_path = "config/hesa.yaml";
  auto loop = std::make_unique<hesa::ControlLoop>(config, options);
  loop->start_devices();
  const std::int64_t period_ns = 2'000'000;
  hesa::RunSnapshot s;
  std::int64_t now = 1'000'000'000;
  bool standby = false;
  bool torque = false;
  const auto run = [&](int ticks, bool release, bool overrun) {
    for (int k = 0; k < ticks; ++k) {
      // With `overrun`, every 97th tick: the previous tick is flagged overran and a period
      // was missed (S11: latches deadline_overrun).
      const bool late = k % 97 == 0;
      loop->tick(now, overrun && late, release);
      while (loop->queue().try_pop(s)) {
        standby = standby || s.out.mode == hesa::Mode::kStandby;
        torque = torque || s.out.legs[0].torque_command_nm != 0.0 ||
                 s.out.legs[1].torque_command_nm != 0.0;
      }
      now += period_ns * (late ? 2 : 1);
    }
  };
  run(500, false, false);  // start-up: first ticks may touch lazily built state
  // The hook counts (an explicit call cannot be elided).
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  const hesa::test::AllocationCounter allocations;
  run(15000, false, false);  // 30 s: calibration, standby, assist request, sign check, walking
  const bool standby_before_release = standby;
  const bool torque_before_release = torque;
  run(1000, true, false);  // wind-down
  run(500, false, true);   // overruns: the fault path
  loop->disable_drives(now);
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_EQ(loop->ticks(), 17000u);
  // The loop did real work: calibration finished, the drives were commanded a torque (the
  // S10 sign check after the assist request; on this integration branch the default
  // simulation never passes it, so assist itself is not reached: see the report), and the
  // overruns latched the S11 fault.
  EXPECT_TRUE(standby_before_release);
  EXPECT_TRUE(torque_before_release);
  EXPECT_TRUE(loop->last_output().faults.test(hesa::Fault::kDeadlineOverrun));
}

// Generator::step (wearer + three devices) allocates nothing: counted over 10^5 ticks with a
// replaced global operator new (tests/support/allocation_counter.hpp).
#include <gtest/gtest.h>

#include "sim/generator.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hesa::sim {
namespace {

TEST(SimAlloc, GeneratorStepAllocatesNothingOver100kTicks) {
  GeneratorConfig config;
  config.wearer.hip_plant.enabled = true;
  config.sensors.sample_loss_probability = 0.01;
  Generator gen(config, *preset_scenario("walk_10min"), 3);
  gen.step();  // warm-up
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  const hesa::test::AllocationCounter allocations;
  std::size_t samples = 0;
  for (int k = 0; k < 100000; ++k) samples += gen.step({0.5, -0.5}).count;
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_GT(samples, 290000u);
}

}  // namespace
}  // namespace hesa::sim

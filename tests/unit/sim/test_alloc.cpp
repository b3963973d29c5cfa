// Generator::step (wearer + three devices) allocates nothing: counted over 10^5 ticks with a
// replaced global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim/generator.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hesa::sim {
namespace {

TEST(SimAlloc, GeneratorStepAllocatesNothingOver100kTicks) {
  GeneratorConfig config;
  config.wearer.hip_plant.enabled = true;
  config.sensors.sample_loss_probability = 0.01;
  Generator gen(config, *preset_scenario("walk_10min"), 3);
  gen.step();  // warm-up
  const long before = g_allocations.load();
  std::size_t samples = 0;
  for (int k = 0; k < 100000; ++k) samples += gen.step({0.5, -0.5}).count;
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(samples, 290000u);
}

}  // namespace
}  // namespace hesa::sim

// The supervisor's tick path never allocates (DESIGN.md: no heap on the control thread).
// This binary replaces the global operator new to count allocations around step().
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "harness.hpp"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that these deletes pair with the malloc-based new above.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace hesa::safety::testing {
namespace {

TEST(Supervisor, step_does_not_allocate_over_1e5_ticks_with_faults_and_resets) {
  Harness h;
  ASSERT_TRUE(h.to_full_assist());
  const std::uint64_t probe = g_allocations.load();
  ::operator delete(::operator new(8));  // the counter is live (a call, not elidable)
  ASSERT_EQ(g_allocations.load(), probe + 1);
  const std::uint64_t before = g_allocations.load();
  for (int i = 0; i < 100'000; ++i) {
    // Cycle through nominal assist, a fault, a reset, calibration and re-entry.
    const int phase = i % 5000;
    h.raw.op.emergency_stop = phase == 1000;
    h.raw.op.reset = phase == 1100;
    h.raw.op.assist = phase < 1500 || phase > 1600;
    h.in.sides[0].torque_desired_nm = phase < 3000 ? 8.0 : -20.0;
    h.step();
  }
  const std::uint64_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GT(h.sup.state().events_total, 0u);
  EXPECT_EQ(h.out.mode, Mode::kAssist);  // the loop really went round fault → assist
}

}  // namespace
}  // namespace hesa::safety::testing

// update() allocates nothing (issue 3: no heap allocation in the per-device update). The global
// operator new of this test binary counts allocations while `counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "estimation/orientation_filter.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// noinline: GCC otherwise inlines the pair into callers and misreports malloc/free as a
// mismatched new/delete (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t size) {
  if (counting.load()) allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hesa::estimation {
namespace {

TEST(OrientationFilter, UpdateAllocatesNothing) {
  OrientationFilter f{OrientationFilterConfig{}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  counting = true;
  {  // the counter itself works (a volatile pointer keeps the pair from being elided)
    int* volatile probe = new int(1);
    delete probe;
  }
  ASSERT_EQ(allocations.load(), 1);
  allocations = 0;
  for (int i = 0; i < 20000; ++i) {
    const double w = (i / 2000) % 2 == 0 ? 0.0 : 3.0;  // rest and movement
    const double dt = 0.001 + 1e-6 * (i % 3);          // coefficient recomputation
    f.update(Vec3(w, 0.1, 0.0), Vec3(0.5, w, 9.8), dt);
    if (i % 997 == 0) f.update(Vec3(nan, 0, 0), Vec3(0, 0, 9.8), dt);
    if (i % 1999 == 0) f.update(Vec3::Zero(), Vec3(0, 0, 9.8), -1.0);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_TRUE(f.state().initialised);
}

}  // namespace
}  // namespace hesa::estimation

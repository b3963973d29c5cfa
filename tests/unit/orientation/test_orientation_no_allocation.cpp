// update() allocates nothing (no heap allocation in the per-device update). The global
// operator new of this test binary (tests/support/allocation_counter.hpp) counts allocations.
#include <gtest/gtest.h>

#include <limits>

#include "estimation/orientation_filter.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hesa::estimation {
namespace {

TEST(OrientationFilter, UpdateAllocatesNothing) {
  OrientationFilter f{OrientationFilterConfig{}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  {  // a new-expression counts too (a volatile pointer keeps the pair from being elided)
    const hesa::test::AllocationCounter probe_allocations;
    int* volatile probe = new int(1);
    delete probe;
    ASSERT_EQ(probe_allocations.count(), 1u);
  }
  const hesa::test::AllocationCounter allocations;
  for (int i = 0; i < 20000; ++i) {
    const double w = (i / 2000) % 2 == 0 ? 0.0 : 3.0;  // rest and movement
    const double dt = 0.001 + 1e-6 * (i % 3);          // coefficient recomputation
    f.update(Vec3(w, 0.1, 0.0), Vec3(0.5, w, 9.8), dt);
    if (i % 997 == 0) f.update(Vec3(nan, 0, 0), Vec3(0, 0, 9.8), dt);
    if (i % 1999 == 0) f.update(Vec3::Zero(), Vec3(0, 0, 9.8), -1.0);
  }
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_TRUE(f.state().initialised);
}

}  // namespace
}  // namespace hesa::estimation

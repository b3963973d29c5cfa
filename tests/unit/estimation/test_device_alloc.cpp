// Counts heap allocations in the per-device update: the global operator new is replaced in this
// test binary (tests/support/allocation_counter.hpp), and the update must not call it
// (DESIGN.md: no allocation on the control thread).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "device_sample_helpers.hpp"
#include "estimation/body_estimator.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hesa::estimation {
namespace {

TEST(EstimationAllocation, DeviceAndBodyUpdatesDoNotAllocate) {
  BodyEstimator body(BodyEstimatorConfig{}, {}, {true, true, true});
  std::mt19937 rng(1);
  std::vector<DeviceSample> log;
  for (int k = 0; k < 3000; ++k) {
    const double ph = 0.03 * k;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      DeviceSample s = testing::raw_dual_sample(
          k * 5'000'000LL, Vec3(0, 0, kStandardGravity_m_s2),
          k < 1000 ? Vec3::Zero() : Vec3(0.2 * std::sin(ph), 0.1, 2.0 * std::sin(ph)),
          Vec3(0.01, 0, 0), Vec3::Zero(), rng);
      s.device = static_cast<DeviceId>(d);
      log.push_back(s);
    }
  }
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  {
    const hesa::test::AllocationCounter vector_allocations;
    std::vector<int> v(10);  // the counter sees the standard allocator too
    EXPECT_GT(vector_allocations.count(), 0u);
  }
  const hesa::test::AllocationCounter allocations;
  body.begin_standing_calibration();
  for (std::size_t k = 0; k < log.size(); k += kDeviceCount) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) body.update_device(log[k + d], SampleUnits::kRaw);
    body.update(log[k].stamp_ns);
  }
  EXPECT_EQ(allocations.count(), 0u) << "allocations in " << log.size() << " device updates";
  EXPECT_TRUE(body.state().bias_calibrated);
}

}  // namespace
}  // namespace hesa::estimation

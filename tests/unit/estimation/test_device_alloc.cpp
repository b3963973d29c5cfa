// Counts heap allocations in the per-device update: the global operator new is replaced in this
// test binary, and the update must not call it (DESIGN.md: no allocation on the control thread).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "device_sample_helpers.hpp"
#include "estimation/body_estimator.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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
  {
    const long before = g_allocations.load();
    std::vector<int> v(10);  // the counter works
    EXPECT_GT(g_allocations.load(), before);
  }
  const long before = g_allocations.load();
  body.begin_standing_calibration();
  for (std::size_t k = 0; k < log.size(); k += kDeviceCount) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) body.update_device(log[k + d], SampleUnits::kRaw);
    body.update(log[k].stamp_ns);
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0) << "allocations in " << log.size() << " device updates";
  EXPECT_TRUE(body.state().bias_calibrated);
}

}  // namespace
}  // namespace hesa::estimation

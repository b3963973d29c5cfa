// The orientation filter on the real walking log (../shared/data/walking/tum_walk4.raw.csv,
// units si, no standing period, sensors not aligned): what it does with a log that starts
// walking. Every device initialises from its first sample, never reports an invalid
// orientation, never finds rest (so it learns no bias), and its gravity estimate stays near 1 g.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "common/body.hpp"
#include "common/units.hpp"
#include "drivers/log/raw_log.hpp"
#include "estimation/orientation_filter.hpp"
#include "tests/support/data_dir.hpp"

namespace hesa::test {
namespace {

TEST(WalkingOrientation, ALogThatStartsWalkingGivesValidOrientationOnEveryDevice) {
  const log::RawLog raw = log::read_raw_log(require_data_file("walking/tum_walk4.raw.csv"));
  struct PerDevice {
    estimation::OrientationFilter filter{estimation::OrientationFilterConfig{}};
    std::int64_t last_ns = 0;
    std::size_t samples = 0;
    std::size_t invalid = 0;
    std::size_t rest = 0;
    double min_gravity_m_s2 = 1e9;
    double max_gravity_m_s2 = 0.0;
  };
  std::array<PerDevice, kDeviceCount> devices;
  for (const DeviceSample& s : raw.samples) {
    PerDevice& d = devices[index(s.device)];
    const double dt_s = d.samples == 0 ? 0.01 : ns_to_s(s.stamp_ns - d.last_ns);
    d.last_ns = s.stamp_ns;
    d.filter.update(Vec3(s.chip1.gyro[0], s.chip1.gyro[1], s.chip1.gyro[2]),
                    Vec3(s.chip1.accel[0], s.chip1.accel[1], s.chip1.accel[2]), dt_s);
    ++d.samples;
    const auto& st = d.filter.state();
    if ((st.flags & estimation::kOrientationInvalidFlags) != 0) ++d.invalid;
    if (st.at_rest) ++d.rest;
    if (!estimation::has_flag(st.flags, estimation::OrientationFlag::kInitialising)) {
      d.min_gravity_m_s2 = std::min(d.min_gravity_m_s2, st.gravity_lowpass_m_s2);
      d.max_gravity_m_s2 = std::max(d.max_gravity_m_s2, st.gravity_lowpass_m_s2);
    }
    ASSERT_TRUE(st.sensor_to_world.coeffs().allFinite());
  }
  std::size_t used = 0;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const PerDevice& d = devices[i];
    if (d.samples == 0) continue;
    ++used;
    std::printf("device %zu: %zu samples, %zu invalid, %zu at rest, gravity %.2f..%.2f m/s^2\n", i,
                d.samples, d.invalid, d.rest, d.min_gravity_m_s2, d.max_gravity_m_s2);
    EXPECT_GT(d.samples, 5000u);
    EXPECT_EQ(d.invalid, 0u) << "device " << i;
    EXPECT_EQ(d.rest, 0u) << "device " << i << ": walking is not rest";
    EXPECT_EQ(d.filter.state().ignored_samples, 0u);
    EXPECT_GT(d.min_gravity_m_s2, 9.0);  // measured 9.52..10.05
    EXPECT_LT(d.max_gravity_m_s2, 10.6);
  }
  EXPECT_EQ(used, 3u);
}

}  // namespace
}  // namespace hesa::test

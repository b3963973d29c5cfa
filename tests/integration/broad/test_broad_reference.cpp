// The fast OrientationFilter and the plain reference (orientation_filter_reference.hpp) give the
// same quaternions, to 1e-12, on the ten BROAD trials (real fast rotation, translation, tapping).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "estimation/orientation_filter_reference.hpp"
#include "tests/integration/broad/broad_trials.hpp"

namespace hesa::test {
namespace {

TEST(BroadOrientation, FastFilterEqualsTheReferenceOnAllTenTrials) {
  const estimation::OrientationFilterConfig config{};
  for (const char* name : kBroadTrials) {
    const BroadTrial t = load_broad_trial(name);
    estimation::OrientationFilter fast(config);
    estimation::OrientationFilterReference reference(config);
    double max_q = 0.0;
    double max_bias = 0.0;
    for (std::size_t i = 0; i < t.t_s.size(); ++i) {
      const double dt = i == 0 ? config.nominal_time_step_s : t.t_s[i] - t.t_s[i - 1];
      fast.update(t.gyro_rad_s[i], t.accel_m_s2[i], dt);
      reference.update(t.gyro_rad_s[i], t.accel_m_s2[i], dt);
      const auto& f = fast.state();
      const auto& r = reference.state();
      max_q = std::max(max_q, (f.sensor_to_world.coeffs() - r.sensor_to_world.coeffs()).norm());
      max_bias = std::max(max_bias, (f.gyro_bias_rad_s - r.gyro_bias_rad_s).norm());
      ASSERT_EQ(f.flags, r.flags) << name << " sample " << i;
      ASSERT_EQ(f.at_rest, r.at_rest) << name << " sample " << i;
    }
    std::printf("BROAD %-44s max |q_fast - q_reference| %.2e, bias %.2e\n", name, max_q, max_bias);
    EXPECT_LT(max_q, 1e-12) << name;
    EXPECT_LT(max_bias, 1e-12) << name;
  }
}

}  // namespace
}  // namespace hesa::test

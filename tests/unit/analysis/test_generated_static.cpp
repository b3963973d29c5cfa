// On a generated static log with the thesis's error model (sim/, the static_1h scenario cut to
// ten minutes) the fused device beats each chip, as the thesis's Tables 2.5, 2.9/2.10 and
// 2.11/2.12 show: lower noise variance, lower bias stability (point B), smaller drifting bias on
// the opposed axes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/imu_characterisation.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"

namespace hesa::analysis {
namespace {

struct Generated {
  DeviceSeries series;
  DeviceCharacterisation result;
};

const Generated& generated() {
  static const Generated g = [] {
    sim::Scenario scenario = *sim::preset_scenario("static_1h");
    scenario.segments.at(0).duration_s = 600.0;
    sim::GeneratorConfig config;
    config.rate_hz = 500.0;
    const sim::GeneratedLog log = sim::generate_log(scenario, config, 7, 1000);
    std::vector<DeviceSample> torso;
    for (const auto& s : log.samples) {
      if (s.device == DeviceId::kTorso) torso.push_back(s);
    }
    estimation::Mpu6050ConverterConfig conversion;
    conversion.accel_range_g = log.config.sensors.accel_range_g;
    conversion.gyro_range_dps = log.config.sensors.gyro_range_dps;
    Generated out;
    out.series = build_device_series(torso, SampleUnits::kRaw, conversion, {});
    out.result = characterise_device(out.series, {});
    return out;
  }();
  return g;
}

TEST(GeneratedStatic, SeriesHasBothChipsAtTheGeneratorRate) {
  const auto& g = generated();
  ASSERT_TRUE(g.series.has_chip2);
  EXPECT_NEAR(g.series.rate_hz, 500.0, 1.0);
  EXPECT_NEAR(g.series.duration_s, 600.0, 1.0);
  EXPECT_EQ(g.series.saturated_samples, 0u);
  // At rest every source reads 1 g of specific force.
  for (std::size_t s = 0; s < 3; ++s) {
    const auto& ch = *g.result.source[s];
    EXPECT_NEAR(std::hypot(ch[0].mean, ch[1].mean, ch[2].mean), 9.81, 0.3) << kSourceNames[s];
  }
}

TEST(GeneratedStatic, FusedNoiseVarianceBelowEachChip) {
  const auto& r = generated().result;
  for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
    const double fused = (*r.source[2])[c].distribution.variance;
    EXPECT_LT(fused, (*r.source[0])[c].distribution.variance) << kAnalysisChannelNames[c];
    EXPECT_LT(fused, (*r.source[1])[c].distribution.variance) << kAnalysisChannelNames[c];
  }
}

TEST(GeneratedStatic, FusedBiasStabilityBelowEachChip) {
  const auto& r = generated().result;
  for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
    const double fused = (*r.source[2])[c].allan_summary.point_b;
    EXPECT_LT(fused, (*r.source[0])[c].allan_summary.point_b) << kAnalysisChannelNames[c];
    EXPECT_LT(fused, (*r.source[1])[c].allan_summary.point_b) << kAnalysisChannelNames[c];
  }
}

TEST(GeneratedStatic, FusedDriftBelowEachChipOnTheOpposedAxes) {
  const auto& r = generated().result;
  for (std::size_t c : {1u, 2u, 4u, 5u}) {  // y and z: chip 2 opposes chip 1
    const auto& f = (*r.source[2])[c].drift;
    ASSERT_TRUE(f.found) << kAnalysisChannelNames[c];
    EXPECT_LT(f.stationary_variance, (*r.source[0])[c].drift.stationary_variance)
        << kAnalysisChannelNames[c];
    EXPECT_LT(f.stationary_variance, (*r.source[1])[c].drift.stationary_variance)
        << kAnalysisChannelNames[c];
  }
}

TEST(GeneratedStatic, WhiteNoiseAsTheThesisFinds) {
  const auto& r = generated().result;
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
      const auto& ch = (*r.source[s])[c];
      EXPECT_NEAR(ch.allan_summary.slope_a, -0.5, 0.05)
          << kSourceNames[s] << kAnalysisChannelNames[c];
      EXPECT_NEAR(ch.psd_summary.slope, 0.0, 0.1) << kSourceNames[s] << kAnalysisChannelNames[c];
    }
  }
  // Chip 1's gyro x variance is the generator's Table 2.9 value (0.0500 (°/s)²) plus its drift.
  EXPECT_NEAR((*r.source[0])[3].distribution.variance, 0.05, 0.005);
}

TEST(GeneratedStatic, SuggestedParametersArePositiveAndFinite) {
  const auto params = suggest_parameters(generated().result);
  ASSERT_EQ(params.size(), 7u);
  for (const auto& p : params) {
    EXPECT_TRUE(std::isfinite(p.value) && p.value > 0.0) << p.key << " = " << p.value;
  }
}

}  // namespace
}  // namespace hesa::analysis

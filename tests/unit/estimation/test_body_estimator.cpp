#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "estimation/body_estimator.hpp"
#include "synthetic_walk.hpp"
#include "tests/support/data_dir.hpp"

namespace hesa::estimation {
namespace {

struct Scores {
  std::array<double, 2> flexion_rmse_deg{}, adduction_rmse_deg{}, rotation_rmse_deg{},
      velocity_rmse_deg_s{};
  std::size_t scored = 0;
};

/// Runs the body estimator over a generated walk, ticking once per sample period, and scores
/// the hip angles against the truth once aligned (after skip_s).
Scores run_walk(const testing::WalkScenario& sc, bool standing, double skip_s,
                CalibrationPhase* final_phase = nullptr) {
  const testing::SyntheticWalk walk(sc);
  const testing::WalkRun run = walk.run();
  BodyEstimator body(BodyEstimatorConfig{}, {}, {true, true, true});
  if (standing) {
    body.begin_standing_calibration();
  } else {
    body.begin_walking_alignment();
  }
  Scores s;
  std::array<double, 2> ef{}, ea{}, er{}, ev{};
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      const DeviceSample& smp = run.samples[k * kDeviceCount + d];
      body.update_device(smp, SampleUnits::kSi);
    }
    body.update(run.samples[k * kDeviceCount].stamp_ns);
    const auto& tr = run.truth[k];
    if (tr.t_s < skip_s) continue;
    for (std::size_t side = 0; side < 2; ++side) {
      const HipOutput& h = body.state().hips[side];
      EXPECT_TRUE(std::isfinite(h.angles.flexion_rad));
      if (!h.valid) {
        ADD_FAILURE() << "hip " << side << " invalid at " << tr.t_s;
        return s;
      }
      const auto sq = [](double x) { return x * x; };
      ef[side] += sq(rad_to_deg(h.angles.flexion_rad - tr.flexion_rad[side]));
      ea[side] += sq(rad_to_deg(h.angles.adduction_rad - tr.adduction_rad[side]));
      er[side] += sq(rad_to_deg(h.angles.internal_rotation_rad - tr.rotation_rad[side]));
      ev[side] += sq(rad_to_deg(h.flexion_velocity_rad_s - tr.flexion_velocity_rad_s[side]));
    }
    ++s.scored;
  }
  const double n = static_cast<double>(s.scored);
  for (std::size_t side = 0; side < 2; ++side) {
    s.flexion_rmse_deg[side] = std::sqrt(ef[side] / n);
    s.adduction_rmse_deg[side] = std::sqrt(ea[side] / n);
    s.rotation_rmse_deg[side] = std::sqrt(er[side] / n);
    s.velocity_rmse_deg_s[side] = std::sqrt(ev[side] / n);
  }
  if (final_phase) *final_phase = body.state().phase;
  return s;
}

TEST(BodyEstimator, GeneratedWalkWithStandingCalibrationMeetsTheAccuracyTargets) {
  testing::WalkScenario sc;
  sc.walking_s = 120.0;
  sc.stop_at_s = 50.0;
  CalibrationPhase phase{};
  const Scores s = run_walk(sc, true, sc.standing_s, &phase);
  EXPECT_EQ(phase, CalibrationPhase::kAligned);
  ASSERT_GT(s.scored, 20000u);
  for (std::size_t side = 0; side < 2; ++side) {
    std::printf("[ metric ] side %zu: flexion %.2f deg, adduction %.2f deg, rotation %.2f deg, "
                "flexion velocity %.2f deg/s RMSE\n",
                side, s.flexion_rmse_deg[side], s.adduction_rmse_deg[side],
                s.rotation_rmse_deg[side], s.velocity_rmse_deg_s[side]);
    EXPECT_LT(s.flexion_rmse_deg[side], 2.0);
    EXPECT_LT(s.adduction_rmse_deg[side], 3.0);
    EXPECT_LT(s.rotation_rmse_deg[side], 3.0);
    EXPECT_LT(s.velocity_rmse_deg_s[side], 10.0);
  }
}

TEST(BodyEstimator, LogThatStartsWalkingAlignsFromTheWalkingItself) {
  testing::WalkScenario sc;
  sc.standing_s = 0.0;
  sc.walking_s = 60.0;
  sc.gyro_bias_rad_s = 0.0;  // no standing period: no bias calibration either
  const testing::SyntheticWalk walk(sc);
  const testing::WalkRun run = walk.run();
  BodyEstimator body(BodyEstimatorConfig{}, {}, {true, true, true});
  body.begin_walking_alignment();
  std::array<double, 2> fmin{1e9, 1e9}, fmax{-1e9, -1e9};
  double aligned_at = -1.0;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) body.update_device(run.samples[k * 3 + d], SampleUnits::kSi);
    body.update(run.samples[k * 3].stamp_ns);
    if (body.state().phase != CalibrationPhase::kAligned) {
      EXPECT_FALSE(body.state().hips[0].valid);
      continue;
    }
    if (aligned_at < 0) aligned_at = run.truth[k].t_s;
    if (run.truth[k].t_s < 30.0 || run.truth[k].t_s > 50.0) continue;
    for (std::size_t side = 0; side < 2; ++side) {
      ASSERT_TRUE(body.state().hips[side].valid);
      fmin[side] = std::min(fmin[side], body.state().hips[side].angles.flexion_rad);
      fmax[side] = std::max(fmax[side], body.state().hips[side].angles.flexion_rad);
    }
  }
  EXPECT_GT(aligned_at, 5.0);
  EXPECT_LT(aligned_at, 20.0);
  // True flexion range per stride ≈ 44° (−12.6° … +31.6°): the zero is the mean posture, the
  // peak-to-peak must survive.
  for (std::size_t side = 0; side < 2; ++side) {
    const double p2p = rad_to_deg(fmax[side] - fmin[side]);
    std::printf("[ metric ] walking-only side %zu flexion peak-to-peak %.1f deg\n", side, p2p);
    EXPECT_NEAR(p2p, 44.0, 4.0);
  }
}

TEST(BodyEstimator, StandingCalibrationOnALogThatStartsWalkingFallsBackToWalkingAlignment) {
  testing::WalkScenario sc;
  sc.standing_s = 0.0;
  sc.walking_s = 40.0;
  sc.gyro_bias_rad_s = 0.0;
  const testing::WalkRun run = testing::SyntheticWalk(sc).run();
  BodyEstimator body(BodyEstimatorConfig{}, {}, {true, true, true});
  body.begin_standing_calibration();
  double fallback_at = -1.0, aligned_at = -1.0;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    for (std::size_t d = 0; d < kDeviceCount; ++d) body.update_device(run.samples[k * 3 + d], SampleUnits::kSi);
    body.update(run.samples[k * 3].stamp_ns);
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      EXPECT_TRUE(body.state().device_flags[d].test(DeviceFlag::kNotCalibrated));  // never rested
    }
    if (fallback_at < 0 && body.state().walking_fallback) fallback_at = run.truth[k].t_s;
    if (aligned_at < 0 && body.state().phase == CalibrationPhase::kAligned) aligned_at = run.truth[k].t_s;
    if (aligned_at < 0) {
      EXPECT_FALSE(body.state().hips[1].valid);
    }
  }
  EXPECT_NEAR(fallback_at, 10.0, 0.1);
  EXPECT_GT(aligned_at, fallback_at);
  EXPECT_LT(aligned_at, 30.0);
  EXPECT_FALSE(body.state().bias_calibrated);
  EXPECT_TRUE(body.state().hips[0].valid && body.state().hips[1].valid);
}

/// tum_walk4: real walking, si, single chip, ~100 Hz, unaligned sensors, no standing period.
TEST(BodyEstimator, RealWalkingLogReplaysWithPlausibleHipFlexion) {
  const std::string path = test::require_data_file("walking/tum_walk4.raw.csv");
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << "cannot open " << path << " (set HESA_DATA_DIR)";
  BodyEstimatorConfig cfg;
  for (auto& d : cfg.devices) d.filters.sample_rate_hz = 100.0;
  BodyEstimator body(cfg, {}, {true, true, true});
  body.begin_walking_alignment();
  std::string line;
  std::int64_t tick = -1;
  std::array<std::vector<double>, 2> flex;
  std::size_t rows = 0;
  std::size_t rejected = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("t_ns", 0) == 0) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> c;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    ASSERT_GE(c.size(), 10u) << line;
    DeviceSample s;
    s.stamp_ns = std::stoll(c[0]);
    const auto dev = device_from_name(c[1]);
    ASSERT_TRUE(dev.has_value()) << c[1];
    s.device = *dev;
    for (std::size_t i = 0; i < 3; ++i) {
      s.chip1.accel[i] = std::stod(c[3 + i]);
      s.chip1.gyro[i] = std::stod(c[6 + i]);
    }
    s.chip1.temperature = c[9].empty() ? std::nan("") : std::stod(c[9]);
    if (tick >= 0 && s.stamp_ns != tick) {
      body.update(tick);
      for (std::size_t side = 0; side < 2; ++side) {
        if (body.state().hips[side].valid) flex[side].push_back(rad_to_deg(body.state().hips[side].angles.flexion_rad));
      }
    }
    tick = s.stamp_ns;
    if (!body.update_device(s, SampleUnits::kSi)) ++rejected;
    ++rows;
  }
  EXPECT_GT(rows, 19000u);
  EXPECT_EQ(rejected, 0u);
  EXPECT_EQ(body.state().phase, CalibrationPhase::kAligned);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    EXPECT_FALSE(body.state().device_flags[d].test(DeviceFlag::kInvalidSample));
  }
  // Peak-to-peak per stride: windows of 1.1 s (≈ one stride at the log's cadence).
  for (std::size_t side = 0; side < 2; ++side) {
    ASSERT_GT(flex[side].size(), 4000u);
    std::size_t in_range = 0, windows = 0;
    double lo_p2p = 1e9, hi_p2p = 0;
    for (std::size_t k = 0; k + 110 <= flex[side].size(); k += 110) {
      double lo = 1e9, hi = -1e9;
      for (std::size_t j = k; j < k + 110; ++j) {
        ASSERT_TRUE(std::isfinite(flex[side][j]));
        lo = std::min(lo, flex[side][j]);
        hi = std::max(hi, flex[side][j]);
      }
      ++windows;
      if (hi - lo >= 25.0 && hi - lo <= 70.0) ++in_range;
      lo_p2p = std::min(lo_p2p, hi - lo);
      hi_p2p = std::max(hi_p2p, hi - lo);
    }
    std::printf("[ metric ] tum_walk4 side %zu: %zu/%zu stride windows with flexion p2p in "
                "[25, 70] deg (min %.1f, max %.1f)\n",
                side, in_range, windows, lo_p2p, hi_p2p);
    EXPECT_GE(static_cast<double>(in_range), 0.9 * static_cast<double>(windows));
  }
}

}  // namespace
}  // namespace hesa::estimation

namespace hesa::estimation {
namespace {

TEST(BodyEstimatorConfig, SchemaDefaultsMatchTheStructDefaults) {
  BodyEstimatorConfig cfg;
  schema::Section root("estimation", "");
  describe(root, cfg);
  ASSERT_NE(root.find_section("hips"), nullptr);
  for (const char* name : {"torso", "thigh_left", "thigh_right"}) {
    const schema::Section* dev = root.find_section(name);
    ASSERT_NE(dev, nullptr) << name;
    const schema::Section* al = dev->find_section("alignment");
    ASSERT_NE(al, nullptr);
    const schema::Field* f = al->find_field("learn_flexion_axis");
    ASSERT_NE(f, nullptr);
    ASSERT_TRUE(f->default_bool.has_value());
    EXPECT_EQ(*f->default_bool, std::string(name) != "torso") << name;
    const schema::Section* est = dev->find_section("estimation");
    ASSERT_NE(est, nullptr);
    for (const char* sub : {"filters", "rest", "static_bias", "orientation"}) {
      EXPECT_NE(est->find_section(sub), nullptr) << sub;
    }
    const schema::Field* rate = est->find_section("filters")->find_field("sample_rate_hz");
    ASSERT_NE(rate, nullptr);
    EXPECT_EQ(*rate->default_number, 200.0);
  }
}

}  // namespace
}  // namespace hesa::estimation

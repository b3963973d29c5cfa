// The real recordings of ../shared/data read without error (found through HESA_DATA_DIR).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdlib.h>  // setenv, unsetenv (POSIX)

#include "drivers/log/imu_csv.hpp"
#include "drivers/log/raw_log.hpp"
#include "tests/support/data_dir.hpp"

namespace hesa::log {
namespace {

TEST(ReferenceData, TumWalk4RawLogReads) {
  const RawLog log = read_raw_log(test::require_data_file("walking/tum_walk4.raw.csv"));
  EXPECT_EQ(log.header.units, SampleUnits::kSi);
  EXPECT_FALSE(log.header.accel_range_g.has_value());
  ASSERT_NE(log.header.metadata.find("source"), nullptr);
  // 19247 lines = 5 preamble lines + 19242 rows (3 devices × 6414 samples).
  ASSERT_EQ(log.samples.size(), 19242u);
  const DeviceSample& first = log.samples.front();
  EXPECT_EQ(first.stamp_ns, 0);
  EXPECT_EQ(first.device, DeviceId::kThighLeft);
  EXPECT_EQ(first.seq, 0);
  EXPECT_FALSE(first.has_chip2);
  EXPECT_EQ(first.chip1.accel[0], -1.66);
  EXPECT_EQ(first.chip1.accel[1], -10.18);
  EXPECT_EQ(first.chip1.gyro[2], -0.443968);
  EXPECT_TRUE(std::isnan(first.chip1.temperature));  // the TUM log has no temperature
  const DeviceSample& last = log.samples.back();
  EXPECT_EQ(last.stamp_ns, 65611566000);
  EXPECT_EQ(last.device, DeviceId::kTorso);
  EXPECT_EQ(last.seq, 6413);
  EXPECT_EQ(last.chip1.accel[1], -9.37);
  EXPECT_EQ(last.chip1.gyro[2], 0.025089);
  std::array<int, kDeviceCount> per_device{};
  for (const auto& s : log.samples) {
    ++per_device[index(s.device)];
    EXPECT_FALSE(s.has_chip2);
  }
  EXPECT_EQ(per_device, (std::array<int, kDeviceCount>{6414, 6414, 6414}));
}

struct BroadTrial {
  const char* name;
  std::size_t imu_rows;
  double last_t_s;
  double last_acc_z_m_s2;
  std::size_t truth_rows;
};
void PrintTo(const BroadTrial& trial, std::ostream* os) { *os << trial.name; }

class BroadTrials : public ::testing::TestWithParam<BroadTrial> {};

TEST_P(BroadTrials, ImuAndTruthRead) {
  const BroadTrial& trial = GetParam();
  const std::string base = std::string("broad/") + trial.name;
  const ImuCsv imu = read_imu_csv(test::require_data_file(base + ".imu.csv"));
  ASSERT_EQ(imu.samples.size(), trial.imu_rows);
  ASSERT_NE(imu.header.metadata.find("sample_rate_hz"), nullptr);
  EXPECT_EQ(*imu.header.metadata.find("sample_rate_hz"), "285.714286");
  EXPECT_EQ(imu.samples.front().t_s, 0.0);
  EXPECT_EQ(imu.samples.back().t_s, trial.last_t_s);
  EXPECT_EQ(imu.samples.back().acc_m_s2[2], trial.last_acc_z_m_s2);

  const TruthCsv truth = read_truth_csv(test::require_data_file(base + ".truth.csv"));
  ASSERT_EQ(truth.rows.size(), trial.truth_rows);
  EXPECT_EQ(truth.rows.back().t_s, trial.last_t_s);
  std::size_t scored = 0;
  std::size_t lost = 0;
  for (const auto& r : truth.rows) {
    if (r.movement) ++scored;
    if (!r.valid()) {
      ++lost;
    } else {
      const double n = std::sqrt(r.q_wxyz[0] * r.q_wxyz[0] + r.q_wxyz[1] * r.q_wxyz[1] +
                                 r.q_wxyz[2] * r.q_wxyz[2] + r.q_wxyz[3] * r.q_wxyz[3]);
      EXPECT_NEAR(n, 1.0, 1e-3) << "t_s " << r.t_s;
    }
  }
  EXPECT_GT(scored, truth.rows.size() / 4);
  EXPECT_LT(lost, truth.rows.size() / 10);
}

// Row counts from `wc -l` minus the preamble (4 lines imu, 2 lines truth); last values from
// `tail -1` of each file.
INSTANTIATE_TEST_SUITE_P(
    Broad, BroadTrials,
    ::testing::Values(
        BroadTrial{"02_undisturbed_slow_rotation_B", 53240, 186.3365, 9.66387113, 53240},
        BroadTrial{"07_undisturbed_fast_rotation_B", 52518, 183.8095, 9.87871013, 52518},
        BroadTrial{"15_undisturbed_fast_translation_A", 52556, 183.9425, 9.74175398, 52556},
        BroadTrial{"25_disturbed_tapping_B", 56494, 197.7255, 9.93380606, 56494}),
    [](const ::testing::TestParamInfo<BroadTrial>& param_info) {
      return "trial" + std::string(param_info.param.name).substr(0, 2);
    });

TEST(ReferenceData, MissingFileNamesFileAndSource) {
  try {
    (void)test::require_data_file("broad/no_such_trial.imu.csv");
    FAIL() << "no exception";
  } catch (const test::MissingDataFile& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_trial.imu.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("BROAD"), std::string::npos) << what;
    EXPECT_NE(what.find("HESA_DATA_DIR"), std::string::npos) << what;
  }
}

TEST(ReferenceData, DataDirIsTheEnvironmentSettingElseTheBuildDefault) {
  const char* saved = std::getenv("HESA_DATA_DIR");
  const std::string saved_value = saved != nullptr ? saved : "";
  ::setenv("HESA_DATA_DIR", "/some/where/else", 1);
  EXPECT_EQ(test::data_dir(), "/some/where/else");
  try {
    (void)test::require_data_file("walking/tum_walk4.raw.csv");
    ADD_FAILURE() << "no exception";
  } catch (const test::MissingDataFile& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/some/where/else/walking/tum_walk4.raw.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("from $HESA_DATA_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find("TUM-Aries-Lab/adaptive-oscillators"), std::string::npos) << what;
  }
  ::unsetenv("HESA_DATA_DIR");
  EXPECT_EQ(test::data_dir(), HESA_DEFAULT_DATA_DIR);
  if (saved != nullptr) ::setenv("HESA_DATA_DIR", saved_value.c_str(), 1);
}

}  // namespace
}  // namespace hesa::log

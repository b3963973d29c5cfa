// imu-csv v1, orientation output and BROAD truth files: round trips, golden text, refusals.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "drivers/log/imu_csv.hpp"

namespace hesa::log {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(ImuCsv, RoundTripIsBitExact) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::uint64_t> any;
  auto finite = [&]() {
    for (;;) {
      const double v = std::bit_cast<double>(any(rng));
      if (std::isfinite(v)) return v;
    }
  };
  std::vector<ImuCsvSample> samples;
  double t = 0.0;
  for (int k = 0; k < 2000; ++k) {
    ImuCsvSample s;
    t += 0.0035;
    s.t_s = t;
    for (double& g : s.gyr_rad_s) g = finite();
    for (double& a : s.acc_m_s2) a = finite();
    samples.push_back(s);
  }
  samples[5].gyr_rad_s = {-0.0, std::numeric_limits<double>::denorm_min(), 1e308};
  std::ostringstream os;
  ImuCsvWriter w(os, {{"sample_rate_hz", "285.714286"}});
  for (const auto& s : samples) w.write(s);
  w.flush();
  const ImuCsv f = read_imu_csv_from_string(os.str(), "rt.imu.csv");
  ASSERT_EQ(f.samples.size(), samples.size());
  EXPECT_EQ(*f.header.metadata.find("sample_rate_hz"), "285.714286");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(bits(f.samples[i].t_s), bits(samples[i].t_s)) << i;
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(bits(f.samples[i].gyr_rad_s[j]), bits(samples[i].gyr_rad_s[j])) << i;
      EXPECT_EQ(bits(f.samples[i].acc_m_s2[j]), bits(samples[i].acc_m_s2[j])) << i;
    }
  }
}

TEST(ImuCsv, GoldenText) {
  std::ostringstream os;
  ImuCsvWriter w(os);
  w.write(ImuCsvSample{0.0035, {0.1, -0.2, 3e-5}, {0.0, 0.5, 9.81}});
  w.flush();
  EXPECT_EQ(os.str(),
            "# hesa imu-csv v1\n"
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n"
            "0.0035,0.1,-0.2,3e-05,0,0.5,9.81\n");
  const ImuCsv f = read_imu_csv_from_string(os.str(), "golden");
  ASSERT_EQ(f.samples.size(), 1u);
  EXPECT_EQ(f.samples[0], (ImuCsvSample{0.0035, {0.1, -0.2, 3e-5}, {0.0, 0.5, 9.81}}));
}

TEST(ImuCsv, WriterRefusesNonFiniteAndBackwardsTime) {
  std::ostringstream os;
  ImuCsvWriter w(os);
  ImuCsvSample s;
  s.acc_m_s2[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.write(s), std::invalid_argument);
  s.acc_m_s2[1] = 0.0;
  s.t_s = 1.0;
  w.write(s);
  s.t_s = 0.5;
  EXPECT_THROW(w.write(s), std::invalid_argument);
}

TEST(Orientation, RoundTripWithExtraColumns) {
  std::ostringstream os;
  OrientationWriter w(os, {"gyro_bias_z_rad_s", "rest"}, {{"filter", "test"}});
  const std::array<double, 4> q1 = {0.7071067811865476, 0.0, 0.7071067811865475, -0.0};
  const std::array<double, 4> q2 = {1.0, 1e-17, -2.5e-3, 0.1};
  const std::array<double, 2> e1 = {1.2345e-4, 1.0};
  const std::array<double, 2> e2 = {-3e-5, 0.0};
  w.write(0.0, q1, e1);
  w.write(0.0035, q2, e2);
  EXPECT_THROW(w.write(0.007, q2), std::invalid_argument);  // missing extras
  std::array<double, 4> bad = q2;
  bad[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(w.write(0.007, bad, e2), std::invalid_argument);
  w.flush();
  const std::string text = os.str();
  EXPECT_EQ(text.substr(0, text.find('\n', text.find('\n') + 1) + 1),
            "# filter: test\nt_s,q_w,q_x,q_y,q_z,gyro_bias_z_rad_s,rest\n");
  const OrientationCsv f = read_orientation_csv_from_string(text, "orient.csv");
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.extra_columns, (std::vector<std::string>{"gyro_bias_z_rad_s", "rest"}));
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(bits(f.rows[0].q_wxyz[i]), bits(q1[i]));
    EXPECT_EQ(bits(f.rows[1].q_wxyz[i]), bits(q2[i]));
  }
  EXPECT_EQ(f.rows[0].extras, (std::vector<double>{e1[0], e1[1]}));
  EXPECT_EQ(f.rows[1].t_s, 0.0035);
}

TEST(Orientation, PlainFiveColumnsNoMagicLine) {
  std::ostringstream os;
  OrientationWriter w(os);
  w.write(1.5, {1.0, 0.0, 0.0, 0.0});
  w.flush();
  EXPECT_EQ(os.str(), "t_s,q_w,q_x,q_y,q_z\n1.5,1,0,0,0\n");
}

TEST(Truth, NanRowsAndMovementFlag) {
  const std::string text =
      "# optical ground truth: quaternion sensor->world\n"
      "t_s,q_w,q_x,q_y,q_z,movement\n"
      "0.000000,nan,nan,nan,nan,0\n"
      "0.003500,0.999721382,-0.0200529313,0.0123961561,-0.00117185604,1\n";
  const TruthCsv f = read_truth_csv_from_string(text, "truth.csv");
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_FALSE(f.rows[0].valid());
  EXPECT_FALSE(f.rows[0].movement);
  EXPECT_TRUE(f.rows[1].valid());
  EXPECT_TRUE(f.rows[1].movement);
  EXPECT_EQ(f.rows[1].q_wxyz[1], -0.0200529313);
  EXPECT_EQ(f.rows[1].t_s, 0.0035);
}

TEST(ImuCsv, StreamingReaderKeepsSampleOnRefusedRow) {
  const std::string text =
      "# hesa imu-csv v1\n"
      "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n"
      "1,0,0,0,0,0,9.81\n"
      "2,0,0,0,0,zz,9.81\n";
  ImuCsvReader r;
  r.open_string(text, "s");
  ImuCsvSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(r.line_number(), 3u);
  try {
    r.next(s);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.line(), 4u);
    EXPECT_EQ(e.column(), 6u);
    EXPECT_EQ(e.column_name(), "acc_y_m_s2");
  }
  EXPECT_EQ(s.t_s, 1.0);  // not half-overwritten by the refused row
}

}  // namespace
}  // namespace hesa::log

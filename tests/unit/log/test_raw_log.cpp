// raw-log v1: exact round trips in both unit modes, golden text, streaming, writer refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "drivers/log/raw_log.hpp"

namespace hesa::log {
namespace {

// Bit-exact comparison (NaN == NaN, -0 != +0): a round trip must give back the same doubles.
void expect_same(double a, double b, const char* what, std::size_t row) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << " row " << row << ": " << a << " vs " << b;
}

void expect_same_sample(const DeviceSample& a, const DeviceSample& b, std::size_t row) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns) << row;
  EXPECT_EQ(a.seq, b.seq) << row;
  EXPECT_EQ(a.device, b.device) << row;
  ASSERT_EQ(a.has_chip2, b.has_chip2) << row;
  auto chip = [&](const ChipReading& x, const ChipReading& y) {
    for (std::size_t i = 0; i < 3; ++i) expect_same(x.accel[i], y.accel[i], "accel", row);
    for (std::size_t i = 0; i < 3; ++i) expect_same(x.gyro[i], y.gyro[i], "gyro", row);
    expect_same(x.temperature, y.temperature, "temperature", row);
  };
  chip(a.chip1, b.chip1);
  if (a.has_chip2) chip(a.chip2, b.chip2);
}

std::vector<DeviceSample> random_samples(SampleUnits units, std::size_t n, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> i16(-32768, 32767);
  std::uniform_int_distribution<std::uint64_t> bits;
  auto any_finite = [&]() {
    // Any finite double: random bit patterns cover every magnitude, subnormals and -0.
    for (;;) {
      const double v = std::bit_cast<double>(bits(rng));
      if (std::isfinite(v)) return v;
    }
  };
  std::vector<DeviceSample> out;
  std::int64_t t = -5;        // negative stamps are legal int64 values
  std::uint16_t seq = 65530;  // wraps during the test
  for (std::size_t k = 0; k < n; ++k) {
    DeviceSample s;
    t += static_cast<std::int64_t>(bits(rng) % 3);  // equal stamps allowed (non-decreasing)
    s.stamp_ns = t;
    s.seq = seq++;
    s.device = static_cast<DeviceId>(k % 3);
    s.has_chip2 = (k % 5) != 0;
    auto fill = [&](ChipReading& c) {
      for (double& a : c.accel) a = units == SampleUnits::kRaw ? i16(rng) : any_finite();
      for (double& g : c.gyro) g = units == SampleUnits::kRaw ? i16(rng) : any_finite();
      c.temperature = units == SampleUnits::kRaw ? i16(rng) : any_finite();
    };
    fill(s.chip1);
    if (s.has_chip2) fill(s.chip2);
    out.push_back(s);
  }
  // Edge values.
  if (units == SampleUnits::kRaw) {
    out[1].chip1.accel = {-32768, 32767, 0};
    out[1].chip2.gyro = {-1, 1, -32768};
  } else {
    out[1].chip1.accel = {-0.0, std::numeric_limits<double>::denorm_min(),
                          std::numeric_limits<double>::max()};
    out[1].chip1.gyro = {0.1, 1.0 / 3.0, -9.80665};
    out[2].chip1.temperature = std::numeric_limits<double>::quiet_NaN();  // no temperature
  }
  return out;
}

RawLogWriterConfig config_for(SampleUnits units) {
  RawLogWriterConfig cfg;
  cfg.units = units;
  if (units == SampleUnits::kRaw) {
    cfg.accel_range_g = 8;
    cfg.gyro_range_dps = 2000;
  }
  cfg.metadata = {{"device_serial", "yimu-0042"}, {"note", "round trip: value with spaces"}};
  return cfg;
}

class RoundTrip : public ::testing::TestWithParam<SampleUnits> {};

TEST_P(RoundTrip, WriteThenReadGivesIdenticalSamplesAndHeader) {
  const SampleUnits units = GetParam();
  const auto samples = random_samples(units, 3000, 7);
  std::ostringstream os;
  RawLogWriter w(os, config_for(units));
  for (const auto& s : samples) w.write(s);
  w.flush();
  const std::string text = os.str();

  const RawLog log = read_raw_log_from_string(text, "roundtrip.raw.csv");
  EXPECT_EQ(log.header.units, units);
  if (units == SampleUnits::kRaw) {
    EXPECT_EQ(log.header.accel_range_g, 8);
    EXPECT_EQ(log.header.gyro_range_dps, 2000);
  } else {
    EXPECT_FALSE(log.header.accel_range_g.has_value());
  }
  ASSERT_NE(log.header.metadata.find("note"), nullptr);
  EXPECT_EQ(*log.header.metadata.find("note"), "round trip: value with spaces");
  EXPECT_EQ(*log.header.metadata.find("device_serial"), "yimu-0042");
  ASSERT_EQ(log.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    expect_same_sample(samples[i], log.samples[i], i);

  // Writing what was read gives the same bytes.
  std::ostringstream again;
  RawLogWriter w2(again, config_for(units));
  for (const auto& s : log.samples) w2.write(s);
  w2.flush();
  EXPECT_EQ(again.str(), text);
}

INSTANTIATE_TEST_SUITE_P(Units, RoundTrip, ::testing::Values(SampleUnits::kRaw, SampleUnits::kSi),
                         [](const ::testing::TestParamInfo<SampleUnits>& param_info) {
                           return param_info.param == SampleUnits::kRaw ? std::string("raw")
                                                                        : std::string("si");
                         });

TEST(RawLog, GoldenTextBothDirections) {
  const std::string golden =
      "# hesa raw-log v1\n"
      "# units: raw\n"
      "# accel_range_g: 4\n"
      "# gyro_range_dps: 500\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n"
      "1000000,torso,65535,10,-8190,300,-5,7,12,-1500,11,8191,-301,-4,-6,-13,-1490\n"
      "1000000,thigh_right,0,-32768,32767,0,1,2,3,-1400,,,,,,,\n";
  DeviceSample a;
  a.stamp_ns = 1'000'000;
  a.device = DeviceId::kTorso;
  a.seq = 65535;
  a.has_chip2 = true;
  a.chip1 = ChipReading{{10, -8190, 300}, {-5, 7, 12}, -1500};
  a.chip2 = ChipReading{{11, 8191, -301}, {-4, -6, -13}, -1490};
  DeviceSample b;
  b.stamp_ns = 1'000'000;
  b.device = DeviceId::kThighRight;
  b.seq = 0;
  b.chip1 = ChipReading{{-32768, 32767, 0}, {1, 2, 3}, -1400};

  std::ostringstream os;
  RawLogWriterConfig cfg;
  cfg.accel_range_g = 4;
  cfg.gyro_range_dps = 500;
  RawLogWriter w(os, cfg);
  w.write(a);
  w.write(b);
  w.flush();
  EXPECT_EQ(os.str(), golden);

  const RawLog log = read_raw_log_from_string(golden, "golden");
  ASSERT_EQ(log.samples.size(), 2u);
  expect_same_sample(log.samples[0], a, 0);
  expect_same_sample(log.samples[1], b, 1);
  EXPECT_FALSE(log.samples[1].has_chip2);
  EXPECT_EQ(log.header.metadata.entries.size(), 3u);  // units and both ranges
}

TEST(RawLog, SiGoldenShortestDecimals) {
  DeviceSample s;
  s.stamp_ns = 5;
  s.device = DeviceId::kThighLeft;
  s.chip1 = ChipReading{
      {-1.66, -10.18, 0.04}, {1.184642, 0.1, 1e-7}, std::numeric_limits<double>::quiet_NaN()};
  std::ostringstream os;
  RawLogWriterConfig cfg;
  cfg.units = SampleUnits::kSi;
  RawLogWriter w(os, cfg);
  w.write(s);
  w.flush();
  const std::string text = os.str();
  EXPECT_NE(text.find("\n5,thigh_left,0,-1.66,-10.18,0.04,1.184642,0.1,1e-07,,,,,,,,\n"),
            std::string::npos)
      << text;
}

TEST(RawLog, StreamingReaderCommentsExtraColumnsAndLineNumbers) {
  const std::string text =
      "# hesa raw-log v1\n"
      "# units: si\n"
      "# free comment without a key\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2,crc32\n"
      "0,torso,0,0,0,9.81,0,0,0,25,0,0,-9.81,0,0,0,,deadbeef\n"
      "# a comment between rows\n"
      "10,torso,1,0,0,9.81,0,0,0,25,,,,,,,,\n";
  RawLogReader r;
  const RawLogHeader& h = r.open_string(text, "mem");
  EXPECT_EQ(h.units, SampleUnits::kSi);
  ASSERT_EQ(h.extra_columns.size(), 1u);
  EXPECT_EQ(h.extra_columns[0], "crc32");
  DeviceSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(r.line_number(), 5u);
  EXPECT_TRUE(s.has_chip2);  // chip 2 without temp2 (si): still a chip-2 reading
  EXPECT_EQ(s.chip2.accel[2], -9.81);
  EXPECT_TRUE(std::isnan(s.chip2.temperature));
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(r.line_number(), 7u);
  EXPECT_FALSE(s.has_chip2);
  EXPECT_EQ(s.stamp_ns, 10);
  EXPECT_FALSE(r.next(s));
  EXPECT_EQ(r.bytes_read(), text.size());
}

TEST(RawLog, FileAndMemoryReadsAgreeAcrossBlockBoundaries) {
  // > 3 MB so the file reader refills its 1 MiB block several times mid-line.
  const auto samples = random_samples(SampleUnits::kSi, 12000, 11);
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("hesa_test_raw_" + std::to_string(::getpid()) + ".csv");
  write_raw_log(path.string(), config_for(SampleUnits::kSi), samples);
  ASSERT_GT(std::filesystem::file_size(path), 3u * detail::LineSource::kBlockBytes);
  const RawLog from_file = read_raw_log(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(from_file.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    expect_same_sample(samples[i], from_file.samples[i], i);
  }
}

TEST(RawLog, MissingFileIsAFormatErrorNamingIt) {
  try {
    (void)read_raw_log("/nonexistent/dir/log.raw.csv");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/log.raw.csv");
    EXPECT_EQ(e.line(), 0u);
    EXPECT_NE(e.message().find("cannot open"), std::string::npos);
  }
}

TEST(RawLogWriter, RefusesWhatItCannotWriteExactly) {
  std::ostringstream os;
  RawLogWriterConfig raw;
  raw.accel_range_g = 4;
  raw.gyro_range_dps = 500;
  RawLogWriter w(os, raw);
  DeviceSample s;
  s.chip1.accel[0] = 1.5;  // not an integer
  EXPECT_THROW(w.write(s), std::invalid_argument);
  s.chip1.accel[0] = 32768;  // not int16
  EXPECT_THROW(w.write(s), std::invalid_argument);
  s.chip1.accel[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.write(s), std::invalid_argument);
  s.chip1.accel[0] = 0;
  s.stamp_ns = 10;
  w.write(s);
  s.stamp_ns = 9;
  EXPECT_THROW(w.write(s), std::invalid_argument);  // backwards
  w.flush();
  // Refused rows left nothing behind: header + one row.
  const RawLog log = read_raw_log_from_string(os.str(), "w");
  EXPECT_EQ(log.samples.size(), 1u);

  RawLogWriterConfig no_ranges;
  EXPECT_THROW(RawLogWriter(os, no_ranges), std::invalid_argument);
  RawLogWriterConfig bad_range = raw;
  bad_range.accel_range_g = 3;
  EXPECT_THROW(RawLogWriter(os, bad_range), std::invalid_argument);
  RawLogWriterConfig reserved = raw;
  reserved.metadata = {{"units", "si"}};
  EXPECT_THROW(RawLogWriter(os, reserved), std::invalid_argument);

  std::ostringstream si_os;
  RawLogWriterConfig si;
  si.units = SampleUnits::kSi;
  RawLogWriter wsi(si_os, si);
  DeviceSample t;
  t.chip1.gyro[1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(wsi.write(t), std::invalid_argument);
}

}  // namespace
}  // namespace hesa::log

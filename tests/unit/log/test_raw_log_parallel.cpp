// read_raw_log_parallel: the same samples and the same first error (file, line, column,
// message) as the streaming RawLogReader, however the data rows are split into chunks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/log/raw_log.hpp"

namespace hesa::log {
namespace {

const std::filesystem::path kBadDir = std::filesystem::path(HESA_SOURCE_DIR) / "tests/data/log/bad";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool same_chip(const ChipReading& a, const ChipReading& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::bit_cast<std::uint64_t>(a.accel[i]) != std::bit_cast<std::uint64_t>(b.accel[i]) ||
        std::bit_cast<std::uint64_t>(a.gyro[i]) != std::bit_cast<std::uint64_t>(b.gyro[i])) {
      return false;
    }
  }
  return std::bit_cast<std::uint64_t>(a.temperature) == std::bit_cast<std::uint64_t>(b.temperature);
}

void expect_same_samples(const std::vector<DeviceSample>& a, const std::vector<DeviceSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& x = a[i];
    const auto& y = b[i];
    ASSERT_TRUE(x.stamp_ns == y.stamp_ns && x.seq == y.seq && x.device == y.device &&
                x.has_chip2 == y.has_chip2 && same_chip(x.chip1, y.chip1) &&
                (!x.has_chip2 || same_chip(x.chip2, y.chip2)))
        << "sample " << i;
  }
}

// A raw-units log of three devices (the thighs single-chip), comment lines among the rows.
std::string raw_log_text(std::size_t rows, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> i16(-32768, 32767);
  std::ostringstream os;
  RawLogWriterConfig cfg;
  cfg.accel_range_g = 4;
  cfg.gyro_range_dps = 500;
  std::vector<DeviceSample> samples;
  for (std::size_t k = 0; k < rows; ++k) {
    DeviceSample s;
    s.stamp_ns = static_cast<std::int64_t>(k / 3) * 1'000'000 - 3'000'000;  // equal stamps too
    s.device = static_cast<DeviceId>(k % 3);
    s.seq = static_cast<std::uint16_t>(65530 + k / 3);
    s.has_chip2 = s.device == DeviceId::kTorso;
    for (auto* c : {&s.chip1, &s.chip2}) {
      for (double& v : c->accel) v = i16(rng);
      for (double& v : c->gyro) v = i16(rng);
      c->temperature = i16(rng);
    }
    if (!s.has_chip2) s.chip2 = ChipReading{};
    samples.push_back(s);
  }
  {
    RawLogWriter w(os, cfg);
    for (const auto& s : samples) w.write(s);
    w.flush();
  }
  // Comment lines in the data region (allowed, skipped), one every 97 lines.
  std::istringstream in(os.str());
  std::string line, out;
  for (std::size_t n = 0; std::getline(in, line); ++n) {
    out += line + "\n";
    if (n > 6 && n % 97 == 0) out += "# a comment among the rows\n";
  }
  return out;
}

std::vector<DeviceSample> only(const std::vector<DeviceSample>& all, std::optional<DeviceId> id) {
  std::vector<DeviceSample> out;
  for (const auto& s : all) {
    if (!id || s.device == *id) out.push_back(s);
  }
  return out;
}

/// what() of the FormatError `read` throws; "" when it reads.
template <typename F>
std::string error_of(F&& read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(RawLogParallel, SameSamplesForEveryChunkCountAndDevice) {
  const std::string text = raw_log_text(3000, 1);
  const RawLog serial = read_raw_log_from_string(text, "gen.csv");
  ASSERT_EQ(serial.samples.size(), 3000u);
  for (std::size_t threads : {1u, 2u, 3u, 7u}) {
    for (std::optional<DeviceId> id :
         {std::optional<DeviceId>{}, std::optional<DeviceId>{DeviceId::kTorso},
          std::optional<DeviceId>{DeviceId::kThighRight}}) {
      const RawLog par = read_raw_log_parallel_from_string(text, "gen.csv", id, threads, 1000);
      EXPECT_EQ(par.header.metadata.entries, serial.header.metadata.entries);
      expect_same_samples(par.samples, only(serial.samples, id));
    }
  }
}

TEST(RawLogParallel, FileReadEqualsStreamingRead) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("hesa_parallel_" + std::to_string(::getpid()) + ".csv");
  // Over 2 MiB, so that the file is really split into chunks (1 MiB minimum per chunk).
  const std::string text = raw_log_text(40000, 2);
  ASSERT_GT(text.size(), std::size_t{2} << 20);
  std::ofstream(path, std::ios::binary) << text;
  const RawLog serial = read_raw_log(path.string());
  const RawLog par = read_raw_log_parallel(path.string(), DeviceId::kTorso, 2);
  expect_same_samples(par.samples, only(serial.samples, DeviceId::kTorso));
  std::filesystem::remove(path);
  EXPECT_EQ(error_of([&] { (void)read_raw_log_parallel(path.string(), {}, 2); }),
            error_of([&] { (void)read_raw_log(path.string()); }));
}

// Every malformed raw log of the corpus: the same message (file, line, column, text) from the
// parallel reader, split into chunks of every size, as from the streaming reader.
TEST(RawLogParallel, BadCorpusRefusedWithTheStreamingReadersMessage) {
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(kBadDir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("raw_", 0) != 0) continue;
    ++files;
    const std::string path = e.path().string();
    const std::string text = slurp(e.path());
    const std::string expected = error_of([&] { (void)read_raw_log(path); });
    ASSERT_FALSE(expected.empty()) << name << " is read by the streaming reader";
    EXPECT_EQ(error_of([&] { (void)read_raw_log_parallel(path, DeviceId::kTorso); }), expected)
        << name;
    for (std::size_t threads : {1u, 2u, 3u, 5u}) {
      for (std::size_t chunk : {1u, 7u, 40u, 200u}) {
        EXPECT_EQ(error_of([&] {
                    (void)read_raw_log_parallel_from_string(text, path, DeviceId::kTorso, threads,
                                                            chunk);
                  }),
                  expected)
            << name << ", " << threads << " threads, chunks ≥ " << chunk << " bytes";
      }
    }
  }
  EXPECT_GT(files, 30u);
}

// A defect at many places of a long log, so that it falls in every chunk, at chunk starts
// and ends: the parallel reader reports exactly what the streaming reader reports.
TEST(RawLogParallel, DefectAnywhereIsReportedAtTheSameLineAndColumn) {
  const std::string good = raw_log_text(600, 3);
  std::vector<std::size_t> starts;  // line starts
  for (std::size_t p = 0; p < good.size(); p = good.find('\n', p) + 1) starts.push_back(p);
  struct Defect {
    const char* what;
    std::string (*apply)(const std::string& line);
  };
  const Defect defects[] = {
      {"non-numeric cell", [](const std::string& l) { return l.substr(0, l.rfind(',')) + ",x1"; }},
      {"int16 overflow",
       [](const std::string& l) {
         const auto c = l.find(',', l.find(',', l.find(',') + 1) + 1);
         return l.substr(0, c) + ",40000" + l.substr(l.find(',', c + 1));
       }},
      {"truncated row", [](const std::string& l) { return l.substr(0, l.rfind(',')); }},
      {"extra column", [](const std::string& l) { return l + ",1"; }},
      {"blank line", [](const std::string&) { return std::string(); }},
      {"backwards time", [](const std::string& l) { return "-99999999" + l.substr(l.find(',')); }},
      {"carriage return", [](const std::string& l) { return l + "\r"; }},
      {"unknown device",
       [](const std::string& l) {
         const auto a = l.find(',');
         return l.substr(0, a) + ",Torso" + l.substr(l.find(',', a + 1));
       }},
  };
  std::size_t checked = 0;
  for (const Defect& d : defects) {
    for (std::size_t li = 8; li + 1 < starts.size(); li += 37) {
      const std::size_t b = starts[li], e = starts[li + 1] - 1;
      const std::string line = good.substr(b, e - b);
      if (line.empty() || line[0] == '#') continue;
      const std::string bad = good.substr(0, b) + d.apply(line) + good.substr(e);
      const std::string expected = error_of([&] { (void)read_raw_log_from_string(bad, "d.csv"); });
      ASSERT_FALSE(expected.empty()) << d.what << " at line " << li + 1;
      for (std::size_t threads : {2u, 3u, 4u}) {
        EXPECT_EQ(error_of([&] {
                    (void)read_raw_log_parallel_from_string(bad, "d.csv", DeviceId::kThighLeft,
                                                            threads, 500);
                  }),
                  expected)
            << d.what << " at line " << li + 1 << ", " << threads << " threads";
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

// A time step back exactly at a chunk boundary is seen across chunks; a row that goes back in
// time and is malformed further on is reported as backwards, as the streaming reader does.
TEST(RawLogParallel, BackwardsTimeAcrossTheChunkBoundary) {
  const std::string head =
      "# hesa raw-log v1\n# units: raw\n# accel_range_g: 4\n# gyro_range_dps: 500\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n";
  const std::string row_a = "2000,torso,1,1,2,3,4,5,6,7,,,,,,,\n";
  const std::string row_b = "1000,torso,2,1,2,3,4,5,6,7,,,,,,,\n";
  const std::string row_b_bad = "1000,torso,2,1,2,x,4,5,6,7,,,,,,,\n";
  for (const std::string& second : {row_b, row_b_bad}) {
    const std::string text = head + row_a + "# comment\n" + second;
    const std::string expected = error_of([&] { (void)read_raw_log_from_string(text, "b.csv"); });
    ASSERT_NE(expected.find("b.csv:8: column 1 (t_ns): backwards time"), std::string::npos)
        << expected;
    // Chunks of ≥ 1 byte: one row per chunk, the comment line starting the second chunk.
    EXPECT_EQ(error_of([&] {
                (void)read_raw_log_parallel_from_string(text, "b.csv", std::nullopt, 3, 1);
              }),
              expected);
  }
}

// Cells the fast path leaves to the strict parser (leading zeros, "-0", 19-digit stamps) are
// read with the strict parser's values.
TEST(RawLogParallel, UnusualButValidCellsReadAsTheStrictParserReadsThem) {
  const std::string text =
      "# hesa raw-log v1\n# units: raw\n# accel_range_g: 4\n# gyro_range_dps: 500\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n"
      "1000000000000000000,torso,-0,007,-0,-32768,32767,0000000000012,5,6,1,2,3,4,5,6,7\n"
      "1000000000000000001,torso,065535,1,2,3,4,5,6,7,,,,,,,\n";
  const RawLog log = read_raw_log_from_string(text, "u.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  const DeviceSample& s = log.samples[0];
  EXPECT_EQ(s.stamp_ns, 1000000000000000000);
  EXPECT_EQ(s.seq, 0);
  EXPECT_EQ(s.chip1.accel[0], 7.0);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.chip1.accel[1]), std::bit_cast<std::uint64_t>(0.0));
  EXPECT_EQ(s.chip1.accel[2], -32768.0);
  EXPECT_EQ(s.chip1.gyro[0], 32767.0);
  EXPECT_EQ(s.chip1.gyro[1], 12.0);
  EXPECT_TRUE(s.has_chip2);
  EXPECT_EQ(s.chip2.temperature, 7.0);
  EXPECT_EQ(log.samples[1].seq, 65535);
  EXPECT_FALSE(log.samples[1].has_chip2);
  expect_same_samples(read_raw_log_parallel_from_string(text, "u.csv", {}, 2, 1).samples,
                      log.samples);
}

// The register cells' fast path (8 bytes at a time when the line has them, else digit by digit)
// against the format's rule, -?[0-9]+ within int16: every int16 value in all 14 register cells,
// and valid and invalid cells in each column with short and long cells after them.
TEST(RawLogParallel, EveryInt16AndNearMissCellsInEveryRegisterColumn) {
  const std::string preamble =
      "# hesa raw-log v1\n# units: raw\n# accel_range_g: 4\n# gyro_range_dps: 500\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n";
  const auto row = [](std::int64_t t, const std::vector<std::string>& cells) {
    std::string r = std::to_string(t) + ",torso,1";
    for (const std::string& c : cells) r += "," + c;
    return r + "\n";
  };
  const auto cell_value = [](const DeviceSample& s, std::size_t k) {
    const ChipReading& c = k < 7 ? s.chip1 : s.chip2;
    const std::size_t i = k % 7;
    return i < 3 ? c.accel[i] : i < 6 ? c.gyro[i - 3] : c.temperature;
  };
  std::string text = preamble;
  for (int v = -32768; v <= 32767; ++v) {
    text += row(v + 40000, std::vector<std::string>(14, std::to_string(v)));
  }
  const RawLog all = read_raw_log_from_string(text, "all.csv");
  ASSERT_EQ(all.samples.size(), 65536u);
  for (std::size_t r = 0; r < all.samples.size(); ++r) {
    for (std::size_t k = 0; k < 14; ++k) {
      ASSERT_EQ(cell_value(all.samples[r], k), static_cast<double>(static_cast<int>(r) - 32768))
          << "row " << r << " cell " << k;
    }
  }
  expect_same_samples(read_raw_log_parallel_from_string(text, "all.csv", {}, 2, 1).samples,
                      all.samples);

  const std::vector<std::string> cells = {
      "0",      "-0",      "7",       "00000",    "000000",  "00000000", "000000000", "32767",
      "-32768", "32768",   "-32769",  "99999",    "-99999",  "100000",   "012345",    "1a",
      "a1",     "1-",      "--1",     "+1",       "-",       "",         " 1",        "1 ",
      "0x1",    "1.0",     "1e3",     "12345678", "-1234567", "3276\x01", "3:",        "/1"};
  for (const std::string& cell : cells) {
    bool valid = !cell.empty() && cell != "-";
    for (std::size_t i = cell[0] == '-' ? 1 : 0; valid && i < cell.size(); ++i) {
      valid = cell[i] >= '0' && cell[i] <= '9';
    }
    double value = 0.0;
    if (valid) {
      const long long parsed = std::stoll(cell);
      valid = parsed >= -32768 && parsed <= 32767;
      value = static_cast<double>(parsed);
    }
    for (const char* filler : {"1", "-32768"}) {
      for (std::size_t k = 0; k < 14; ++k) {
        std::vector<std::string> cs(14, filler);
        cs[k] = cell;
        const std::string one = preamble + row(5, cs);
        SCOPED_TRACE("cell '" + cell + "' in register column " + std::to_string(k) +
                     ", others " + filler);
        if (valid) {
          const RawLog log = read_raw_log_from_string(one, "one.csv");
          ASSERT_EQ(log.samples.size(), 1u);
          EXPECT_EQ(cell_value(log.samples[0], k), value);
          EXPECT_EQ(cell_value(log.samples[0], (k + 1) % 14), std::stod(filler));
        } else {
          try {
            (void)read_raw_log_from_string(one, "one.csv");
            ADD_FAILURE() << "accepted";
          } catch (const FormatError& e) {
            EXPECT_EQ(e.line(), 6u);
            // An empty a2x makes the row a single-chip row: refused at the first filled cell.
            EXPECT_EQ(e.column(), cell.empty() && k == 7 ? 12 : 4 + k) << e.what();
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace hesa::log

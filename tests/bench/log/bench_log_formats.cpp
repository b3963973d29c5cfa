// raw-log v1 parsing throughput (target: >= 200 MB/s, one hour of three devices at
// 500 Hz in about two seconds). Figures in BENCHMARKS.md, "Data formats".
//
//   build/release/tests/bench/log/bench_log_formats
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/log/imu_csv.hpp"
#include "drivers/log/raw_log.hpp"
#include "estimation/mpu6050_converter.hpp"
#include "tests/support/data_dir.hpp"

namespace {

using hesa::DeviceId;
using hesa::DeviceSample;
using hesa::SampleUnits;
using namespace hesa::log;

// One hour, three dual-chip devices at 500 Hz, raw units: plausible register values (gravity
// on one axis, a walking-like swing, sensor noise), so the digit counts are realistic.
std::string make_raw_log(double duration_s, SampleUnits units) {
  std::ostringstream os;
  RawLogWriterConfig cfg;
  cfg.units = units;
  cfg.accel_range_g = 4;
  cfg.gyro_range_dps = 500;
  cfg.metadata = {{"source", "bench_log_formats generated"}};
  RawLogWriter w(os, cfg);
  const auto rows_per_device = static_cast<std::int64_t>(duration_s * 500.0);
  std::uint64_t lcg = 0x9E3779B97F4A7C15ull;
  auto noise = [&lcg](int amplitude) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((lcg >> 33) % static_cast<std::uint64_t>(2 * amplitude + 1)) -
           amplitude;
  };
  const hesa::estimation::Mpu6050Converter to_si{{4.0, 500.0}};
  DeviceSample s;
  s.has_chip2 = true;
  for (std::int64_t k = 0; k < rows_per_device; ++k) {
    const double t_s = static_cast<double>(k) / 500.0;
    for (int d = 0; d < 3; ++d) {
      s.stamp_ns = k * 2'000'000 + d * 10'000;
      s.device = static_cast<DeviceId>(d);
      s.seq = static_cast<std::uint16_t>(k & 0xFFFF);
      const double swing = std::sin(2.0 * 3.14159265358979 * 0.9 * t_s + d);
      auto fill = [&](hesa::ChipReading& c, int sign) {
        c.accel = {std::round(1200 * swing + noise(40)),
                   static_cast<double>(sign * (8192 + noise(60))),
                   std::round(sign * (300 * swing + noise(40)))};
        c.gyro = {static_cast<double>(noise(30)), static_cast<double>(sign * noise(30)),
                  std::round(sign * (4000 * swing + noise(30)))};
        c.temperature = static_cast<double>(-1500 + noise(20));
        if (units == SampleUnits::kSi) {
          const hesa::estimation::ImuSi si = to_si.convert(c, SampleUnits::kRaw).si;
          for (int i = 0; i < 3; ++i) {
            c.accel[static_cast<std::size_t>(i)] = si.accel_m_s2[i];
            c.gyro[static_cast<std::size_t>(i)] = si.gyro_rad_s[i];
          }
          c.temperature = si.temperature_c;
        }
      };
      fill(s.chip1, 1);
      fill(s.chip2, -1);
      w.write(s);
    }
  }
  w.flush();
  return std::move(os).str();
}

const std::string& hour_raw() {
  static const std::string text = make_raw_log(3600.0, SampleUnits::kRaw);
  return text;
}

// Parses everything; returns the rows (and a checksum so nothing is optimised away).
std::int64_t parse_all(RawLogReader& reader) {
  DeviceSample s;
  std::int64_t rows = 0;
  double sum = 0.0;
  while (reader.next(s)) {
    ++rows;
    sum += s.chip1.accel[1];
  }
  benchmark::DoNotOptimize(sum);
  return rows;
}

void BM_RawLog_Hour_Raw_Memory(benchmark::State& state) {
  const std::string& text = hour_raw();
  std::int64_t rows = 0;
  for (auto _ : state) {
    RawLogReader reader;
    reader.open_string(text, "generated-hour.raw.csv");
    rows = parse_all(reader);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
}
BENCHMARK(BM_RawLog_Hour_Raw_Memory)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// The same hour through a file (page cache warm after the first pass): open(path) + next().
void BM_RawLog_Hour_Raw_File(benchmark::State& state) {
  const std::string& text = hour_raw();
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("hesa_bench_hour_" + std::to_string(::getpid()) + ".raw.csv");
  {
    std::ofstream os(path, std::ios::binary);
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  std::int64_t rows = 0;
  for (auto _ : state) {
    RawLogReader reader;
    reader.open(path.string());
    rows = parse_all(reader);
  }
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_RawLog_Hour_Raw_File)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// si units (decimals): ten minutes generated, parsed from memory.
void BM_RawLog_TenMinutes_Si_Memory(benchmark::State& state) {
  static const std::string text = make_raw_log(600.0, SampleUnits::kSi);
  for (auto _ : state) {
    RawLogReader reader;
    reader.open_string(text, "generated-10min-si.raw.csv");
    benchmark::DoNotOptimize(parse_all(reader));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
}
BENCHMARK(BM_RawLog_TenMinutes_Si_Memory)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// The real walking log (si units, single-chip, 1.66 MB) from its file.
void BM_RawLog_TumWalk4_File(benchmark::State& state) {
  std::string path;
  try {
    path = hesa::test::require_data_file("walking/tum_walk4.raw.csv");
  } catch (const hesa::test::MissingDataFile& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  for (auto _ : state) {
    RawLogReader reader;
    reader.open(path);
    benchmark::DoNotOptimize(parse_all(reader));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * bytes);
}
BENCHMARK(BM_RawLog_TumWalk4_File)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// imu-csv: a BROAD trial (4.5 MB).
void BM_ImuCsv_Broad02_File(benchmark::State& state) {
  std::string path;
  try {
    path = hesa::test::require_data_file("broad/02_undisturbed_slow_rotation_B.imu.csv");
  } catch (const hesa::test::MissingDataFile& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  for (auto _ : state) {
    ImuCsvReader reader;
    reader.open(path);
    ImuCsvSample s;
    double sum = 0.0;
    while (reader.next(s)) sum += s.acc_m_s2[2];
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * bytes);
}
BENCHMARK(BM_ImuCsv_Broad02_File)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace

// The generator's files: the raw log written through drivers/log reads back to the same
// samples, and the truth CSV has the documented columns.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "drivers/log/raw_log.hpp"
#include "sim/generator.hpp"
#include "sim/truth_csv.hpp"

namespace hesa::sim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TEST(SimOutput, RawLogRoundTripsThroughTheFormatsReader) {
  Scenario s = parse_scenario("stand duration_s=1\nwalk duration_s=2 speed_m_s=1.4", "t");
  GeneratorConfig config;
  config.sensors.sample_loss_probability = 0.01;
  const GeneratedLog log = generate_log(s, config, 4);
  std::ostringstream out;
  log::RawLogWriterConfig wc;
  wc.accel_range_g = 4;
  wc.gyro_range_dps = 500;
  {
    log::RawLogWriter writer(out, wc);
    for (const auto& sample : log.samples) writer.write(sample);
    writer.flush();
  }
  const log::RawLog back = log::read_raw_log_from_string(out.str(), "generated");
  ASSERT_EQ(back.samples.size(), log.samples.size());
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].stamp_ns, log.samples[i].stamp_ns);
    EXPECT_EQ(back.samples[i].seq, log.samples[i].seq);
    EXPECT_EQ(back.samples[i].device, log.samples[i].device);
    EXPECT_EQ(back.samples[i].chip1.gyro, log.samples[i].chip1.gyro);
    EXPECT_EQ(back.samples[i].chip2.accel, log.samples[i].chip2.accel);
    EXPECT_EQ(back.samples[i].chip2.temperature, log.samples[i].chip2.temperature);
  }
}

TEST(SimOutput, TruthCsvHasTheDocumentedColumnsAndEmptyPhaseWhileStanding) {
  Scenario s = parse_scenario("stand duration_s=1\nwalk duration_s=3 speed_m_s=1.2", "t");
  Generator gen(GeneratorConfig{}, s, 2);
  std::ostringstream out;
  TruthCsvWriter writer(out, truth_metadata(gen, 2));
  int heel_strikes = 0;
  while (!gen.done()) {
    gen.step();
    const TruthRow row = make_truth_row(gen.stamp_ns(), gen.truth());
    heel_strikes += row.legs[0].heel_strike + row.legs[1].heel_strike;
    writer.write(row);
  }
  writer.flush();
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kTruthMagic);
  std::vector<std::string> meta;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) meta.push_back(line);
  EXPECT_EQ(meta[0], "# scenario: t");
  EXPECT_EQ(meta[1], "# seed: 2");
  const auto header = split(line);
  ASSERT_EQ(header.size(), 30u);
  EXPECT_EQ(header[0], "t_ns");
  EXPECT_EQ(header[4], "left_phase");
  EXPECT_EQ(header[7], "left_hip_flexion_deg");
  EXPECT_EQ(header[11], "right_phase");
  EXPECT_EQ(header[29], "thigh_right_qz");
  std::getline(in, line);
  auto first = split(line);
  ASSERT_EQ(first.size(), 30u);
  EXPECT_EQ(first[1], "0");   // standing
  EXPECT_EQ(first[4], "");    // no phase while not walking
  int rows = 1, strikes_in_file = 0;
  std::string last;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), 30u) << line;
    strikes_in_file += (cells[6] == "1") + (cells[13] == "1");
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 2000);
  EXPECT_EQ(strikes_in_file, heel_strikes);
  EXPECT_GE(heel_strikes, 3);
  const auto end = split(last);
  EXPECT_EQ(end[1], "1");
  EXPECT_NE(end[4], "");
}

}  // namespace
}  // namespace hesa::sim

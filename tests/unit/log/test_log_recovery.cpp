// S32: a recording cut mid-row (crash, power cut, full disk) is read up to the cut when the
// reader is told to expect it, and refused whole otherwise; a corrupt time stamp (a jump of more
// than 60 s between rows) is refused at its row, in both the fast and the strict parser.
#include <gtest/gtest.h>

#include <string>

#include "drivers/log/format_error.hpp"
#include "drivers/log/raw_log.hpp"

namespace hesa::log {
namespace {

const std::string kHeader =
    "# hesa raw-log v1\n"
    "# units: raw\n"
    "# accel_range_g: 4\n"
    "# gyro_range_dps: 500\n"
    "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n";

std::string row(std::int64_t t_ns, int seq) {
  return std::to_string(t_ns) + ",torso," + std::to_string(seq) +
         ",1,2,3,4,5,6,7,-1,-2,-3,-4,-5,-6,-7\n";
}

int count_rows(RawLogReader& reader) {
  DeviceSample s;
  int n = 0;
  while (reader.next(s)) ++n;
  return n;
}

TEST(S32LogRecovery, TornLastRowIsRefusedByDefault) {
  const std::string text = kHeader + row(1000, 0) + row(3000, 1) + "5000,torso,2,1,2,3";
  RawLogReader reader;
  reader.open_string(text, "cut.csv");
  DeviceSample s;
  ASSERT_TRUE(reader.next(s));
  ASSERT_TRUE(reader.next(s));
  try {
    reader.next(s);
    FAIL() << "a torn last line was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.csv:8:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(S32LogRecovery, TornLastRowEndsTheRowsWhenToleratedAndIsNamed) {
  const std::string text = kHeader + row(1000, 0) + row(3000, 1) + "5000,torso,2,1,2,3";
  RawLogReader reader;
  reader.open_string(text, "cut.csv");
  reader.tolerate_torn_tail(true);
  EXPECT_EQ(count_rows(reader), 2);
  EXPECT_EQ(reader.torn_line(), 8u);
}

TEST(S32LogRecovery, CompleteFileHasNoTornLine) {
  const std::string text = kHeader + row(1000, 0) + row(3000, 1);
  RawLogReader reader;
  reader.open_string(text, "whole.csv");
  reader.tolerate_torn_tail(true);
  EXPECT_EQ(count_rows(reader), 2);
  EXPECT_EQ(reader.torn_line(), 0u);
}

TEST(S32LogRecovery, TornTailInsideAMalformedFileStillFailsAtTheBadRow) {
  // Tolerating the cut does not tolerate anything else: a bad row before it is refused.
  const std::string text = kHeader + row(1000, 0) + "2000,torso,x,1,2,3,4,5,6,7,,,,,,,\n" + "30";
  RawLogReader reader;
  reader.open_string(text, "bad.csv");
  reader.tolerate_torn_tail(true);
  DeviceSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_THROW(reader.next(s), FormatError);
}

void expect_jump_refused(const std::string& text) {
  RawLogReader reader;
  reader.open_string(text, "jump.csv");
  DeviceSample s;
  ASSERT_TRUE(reader.next(s));
  try {
    reader.next(s);
    FAIL() << "a corrupt time stamp was accepted";
  } catch (const FormatError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("jump.csv:7:"), std::string::npos) << m;
    EXPECT_NE(m.find("time jump"), std::string::npos) << m;
  }
}

TEST(S32LogRecovery, CorruptTimeStampFarAheadIsRefusedAtItsRow) {
  // The case that made a replay tick through centuries: t_ns + 9e18 on one row.
  expect_jump_refused(kHeader + row(1'000'000'000, 0) + row(9'000'000'001'000'000'000, 1));
}

TEST(S32LogRecovery, JumpJustOverSixtySecondsIsRefused) {
  expect_jump_refused(kHeader + row(1'000'000'000, 0) + row(61'000'000'001, 1));
}

TEST(S32LogRecovery, JumpInTheStrictParserIsRefusedToo) {
  // SI units always take the strict parser (the fast one reads raw register rows only).
  const std::string si_header =
      "# hesa raw-log v1\n"
      "# units: si\n"
      "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2\n";
  const std::string cells = ",0.1,9.8,0.2,0.01,0.02,0.03,30.5,,,,,,,\n";
  const std::string text =
      si_header + "1000000000,torso,0" + cells + "900000000000,torso,1" + cells;
  RawLogReader reader;
  reader.open_string(text, "jump.csv");  // the reader does not copy: text outlives it
  DeviceSample s;
  ASSERT_TRUE(reader.next(s));
  try {
    reader.next(s);
    FAIL() << "a corrupt time stamp was accepted";
  } catch (const FormatError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("jump.csv:5:"), std::string::npos) << m;
    EXPECT_NE(m.find("time jump"), std::string::npos) << m;
  }
}

TEST(S32LogRecovery, GapOfSixtySecondsIsAccepted) {
  const std::string text = kHeader + row(1'000'000'000, 0) + row(61'000'000'000, 1);
  RawLogReader reader;
  reader.open_string(text, "gap.csv");
  EXPECT_EQ(count_rows(reader), 2);
}

}  // namespace
}  // namespace hesa::log

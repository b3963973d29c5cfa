// The yIMU codec against golden frames written out by hand from docs/yimu-protocol.md.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/imu/device_clock.hpp"
#include "drivers/imu/frame_sample.hpp"
#include "drivers/imu/yimu_decoder.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {
namespace {

// docs/yimu-protocol.md, example 1: single chip, device 1, seq 0x0102, time 0x04030201 us.
constexpr std::array<std::uint8_t, 28> kGoldenSingle = {
    0xA5, 0x5A, 0x17, 0x01, 0x01, 0x00, 0x02, 0x01, 0x01, 0x02, 0x03, 0x04, 0x00, 0x01,
    0xFF, 0xFF, 0x40, 0x00, 0xFD, 0xF7, 0x7F, 0xFF, 0x80, 0x00, 0x00, 0x00, 0xAC, 0xCD};
// Example 2: dual chip, device 0, seq 0xFFFF, time 0xFFFFFFFF us.
constexpr std::array<std::uint8_t, 42> kGoldenDual = {
    0xA5, 0x5A, 0x25, 0x01, 0x00, 0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00,
    0x00, 0x00, 0x20, 0x00, 0x00, 0x00, 0x00, 0x83, 0xFF, 0x7D, 0x00, 0x01, 0x00, 0x00,
    0x00, 0x00, 0xE0, 0x00, 0x01, 0x54, 0xFF, 0x7D, 0x00, 0x83, 0xFF, 0xFF, 0x27, 0xCA};

YimuFrame golden_single() {
  YimuFrame f;
  f.device_id = 1;
  f.seq = 0x0102;
  f.device_time_us = 0x04030201;
  f.chip1 = {{1, -1, 16384}, -521, {32767, -32768, 0}};
  return f;
}
YimuFrame golden_dual() {
  YimuFrame f;
  f.device_id = 0;
  f.flags = kFlagChip2Present;
  f.seq = 0xFFFF;
  f.device_time_us = 0xFFFFFFFF;
  f.chip1 = {{0, 0, 8192}, 0, {131, -131, 1}};
  f.chip2 = {{0, 0, -8192}, 340, {-131, 131, -1}};
  return f;
}

std::vector<std::uint8_t> bytes_of(const YimuFrame& f) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  const std::size_t n = encode(f, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

struct Decoded {
  std::vector<YimuFrame> frames;
};
Decoded decode_all(YimuDecoder& d, const std::vector<std::uint8_t>& bytes) {
  Decoded out;
  std::size_t at = 0;
  YimuFrame f;
  while (at < bytes.size()) {
    at += d.feed(std::span<const std::uint8_t>(bytes.data() + at, bytes.size() - at));
    while (d.next(f)) out.frames.push_back(f);
  }
  return out;
}

std::uint16_t crc_bitwise(const std::vector<std::uint8_t>& data) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : data) {
    for (int i = 7; i >= 0; --i) {
      const bool in = ((b >> i) & 1) != 0;
      const bool top = (crc & 0x8000) != 0;
      crc = static_cast<std::uint16_t>(crc << 1);
      if (in != top) crc ^= 0x1021;
    }
  }
  return crc;
}

TEST(YimuCrc, CheckValueOf123456789Is0x29B1) {
  const std::vector<std::uint8_t> s = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_ccitt(s), 0x29B1);
  EXPECT_EQ(crc_bitwise(s), 0x29B1);
}

TEST(YimuCrc, TableMatchesBitwiseReference) {
  std::vector<std::uint8_t> data;
  for (int i = 0; i < 300; ++i) {
    data.push_back(static_cast<std::uint8_t>(i * 37 + 11));
    ASSERT_EQ(crc16_ccitt(data), crc_bitwise(data)) << "length " << data.size();
  }
}

TEST(YimuProtocol, LengthsFromTheDocument) {
  EXPECT_EQ(body_length(false), 23u);
  EXPECT_EQ(body_length(true), 37u);
  EXPECT_EQ(kMinFrameBytes, 28u);
  EXPECT_EQ(kMaxFrameBytes, 42u);
}

TEST(YimuProtocol, EncodesGoldenFramesExactly) {
  const auto single = bytes_of(golden_single());
  EXPECT_EQ(single, std::vector<std::uint8_t>(kGoldenSingle.begin(), kGoldenSingle.end()));
  const auto dual = bytes_of(golden_dual());
  EXPECT_EQ(dual, std::vector<std::uint8_t>(kGoldenDual.begin(), kGoldenDual.end()));
}

TEST(YimuProtocol, EncoderClearsUndefinedFlagBits) {
  YimuFrame f = golden_single();
  f.flags = 0xF8;
  EXPECT_EQ(bytes_of(f), std::vector<std::uint8_t>(kGoldenSingle.begin(), kGoldenSingle.end()));
}

TEST(YimuDecoder, DecodesGoldenFrames) {
  YimuDecoder d;
  std::vector<std::uint8_t> stream(kGoldenSingle.begin(), kGoldenSingle.end());
  stream.insert(stream.end(), kGoldenDual.begin(), kGoldenDual.end());
  const auto out = decode_all(d, stream);
  ASSERT_EQ(out.frames.size(), 2u);
  EXPECT_EQ(out.frames[0], golden_single());
  EXPECT_EQ(out.frames[1], golden_dual());
  EXPECT_EQ(d.stats().frames, 2u);
  EXPECT_EQ(d.stats().crc_errors, 0u);
  EXPECT_EQ(d.stats().skipped_bytes, 0u);
}

TEST(YimuDecoder, ByteAtATime) {
  YimuDecoder d;
  YimuFrame f;
  int got = 0;
  for (std::size_t i = 0; i < kGoldenDual.size(); ++i) {
    ASSERT_EQ(d.feed(std::span<const std::uint8_t>(&kGoldenDual[i], 1)), 1u);
    while (d.next(f)) {
      ++got;
      EXPECT_EQ(i, kGoldenDual.size() - 1) << "a frame before its last byte";
    }
  }
  EXPECT_EQ(got, 1);
  EXPECT_EQ(f, golden_dual());
}

TEST(YimuDecoder, ResynchronisesAfterGarbageIncludingSyncBytes) {
  YimuDecoder d;
  std::vector<std::uint8_t> stream = {0x00, 0xA5, 0x13, 0xA5, 0x5A, 0x99, 0xA5,
                                      0x5A, 0x25, 0x01, 0x00, 0x08, 0xA5};
  const std::size_t garbage = stream.size();
  stream.insert(stream.end(), kGoldenDual.begin(), kGoldenDual.end());
  const auto out = decode_all(d, stream);
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ(out.frames[0], golden_dual());
  EXPECT_EQ(d.stats().skipped_bytes, garbage);
  EXPECT_EQ(d.stats().bad_headers, 2u);  // A5 5A 99 (length) and A5 5A 25 01 00 07 (flags)
  EXPECT_EQ(d.stats().crc_errors, 0u);
}

TEST(YimuDecoder, RejectsBadCrcAndCountsIt) {
  YimuDecoder d;
  auto bad = std::vector<std::uint8_t>(kGoldenDual.begin(), kGoldenDual.end());
  bad[41] ^= 0x01;
  auto stream = bad;
  const auto good = bytes_of(golden_single());
  stream.insert(stream.end(), good.begin(), good.end());
  const auto out = decode_all(d, stream);
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ(out.frames[0], golden_single());
  EXPECT_EQ(d.stats().crc_errors, 1u);
  EXPECT_EQ(d.stats().skipped_bytes, 42u);
}

TEST(YimuDecoder, EverySingleBitFlipIsRejected) {
  const std::vector<std::uint8_t> good(kGoldenDual.begin(), kGoldenDual.end());
  for (std::size_t bit = 0; bit < good.size() * 8; ++bit) {
    auto bad = good;
    bad[bit / 8] = static_cast<std::uint8_t>(bad[bit / 8] ^ (1u << (bit % 8)));
    YimuDecoder d;
    const auto out = decode_all(d, bad);
    EXPECT_TRUE(out.frames.empty()) << "bit " << bit << " flipped was accepted";
  }
}

TEST(YimuDecoder, TruncatedFrameDoesNotHideTheNextOne) {
  YimuFrame a = golden_dual();
  a.seq = 10;
  YimuFrame b = a;
  b.seq = 11;
  YimuFrame c = a;
  c.seq = 12;
  auto stream = bytes_of(a);
  auto tb = bytes_of(b);
  stream.insert(stream.end(), tb.begin(), tb.begin() + 20);  // b cut after 20 bytes
  auto tc = bytes_of(c);
  stream.insert(stream.end(), tc.begin(), tc.end());
  YimuDecoder d;
  const auto out = decode_all(d, stream);
  ASSERT_EQ(out.frames.size(), 2u);
  EXPECT_EQ(out.frames[0].seq, 10);
  EXPECT_EQ(out.frames[1].seq, 12);
  EXPECT_EQ(d.stats().crc_errors, 1u);
  EXPECT_EQ(d.stats().lost, 1u);
  EXPECT_EQ(d.stats().skipped_bytes, 20u);
}

TEST(YimuDecoder, CountsLostDuplicatesAcrossTheWrap) {
  YimuFrame f = golden_single();
  std::vector<std::uint8_t> stream;
  const std::uint16_t seqs[] = {65533, 65534, 65535, 0, 0, 3, 4, 4, 4, 5, 100};
  for (std::uint16_t s : seqs) {
    f.seq = s;
    const auto b = bytes_of(f);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  YimuDecoder d;
  const auto out = decode_all(d, stream);
  EXPECT_EQ(out.frames.size(), 8u);  // two 0s -> one, three 4s -> one
  EXPECT_EQ(d.stats().duplicates, 3u);
  EXPECT_EQ(d.stats().lost, 2u + 94u);  // 1, 2 and 6..99
  EXPECT_EQ(d.stats().seq_backward, 0u);
}

TEST(YimuDecoder, BackwardJumpIsARestartNotALoss) {
  YimuFrame f = golden_single();
  std::vector<std::uint8_t> stream;
  for (std::uint16_t s :
       {std::uint16_t{30000}, std::uint16_t{30001}, std::uint16_t{0}, std::uint16_t{1}}) {
    f.seq = s;
    const auto b = bytes_of(f);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  YimuDecoder d;
  EXPECT_EQ(decode_all(d, stream).frames.size(), 4u);
  EXPECT_EQ(d.stats().seq_backward, 1u);
  EXPECT_EQ(d.stats().lost, 0u);
}

TEST(YimuDecoder, SequencesAreTrackedPerDeviceId) {
  YimuFrame a = golden_single();
  YimuFrame b = golden_single();
  b.device_id = 2;
  std::vector<std::uint8_t> stream;
  for (std::uint16_t s = 0; s < 5; ++s) {
    a.seq = s;
    b.seq = static_cast<std::uint16_t>(1000 + s);
    for (const auto& fr : {a, b}) {
      const auto bytes = bytes_of(fr);
      stream.insert(stream.end(), bytes.begin(), bytes.end());
    }
  }
  YimuDecoder d;
  EXPECT_EQ(decode_all(d, stream).frames.size(), 10u);
  EXPECT_EQ(d.stats().lost, 0u);
}

TEST(YimuDecoder, ResetStreamDropsPartialBytesButKeepsSequence) {
  YimuFrame f = golden_dual();
  f.seq = 7;
  auto first = bytes_of(f);
  YimuDecoder d;
  decode_all(d, first);
  f.seq = 8;
  auto partial = bytes_of(f);
  partial.resize(30);
  decode_all(d, partial);
  EXPECT_EQ(d.buffered(), 30u);
  d.reset_stream();
  EXPECT_EQ(d.buffered(), 0u);
  f.seq = 20;
  const auto out = decode_all(d, bytes_of(f));
  ASSERT_EQ(out.frames.size(), 1u);
  EXPECT_EQ(d.stats().lost, 12u);  // 8..19
  EXPECT_EQ(d.stats().stream_resets, 1u);
  EXPECT_EQ(d.stats().skipped_bytes, 30u);
}

TEST(YimuDecoder, FeedNeverOverflowsAndAlwaysMakesProgress) {
  YimuDecoder d;
  std::vector<std::uint8_t> lots(5000, 0x42);
  std::size_t taken = 0;
  YimuFrame f;
  int rounds = 0;
  while (taken < lots.size()) {
    const std::size_t n =
        d.feed(std::span<const std::uint8_t>(lots.data() + taken, lots.size() - taken));
    ASSERT_GT(n, 0u);
    taken += n;
    while (d.next(f)) {
    }
    ++rounds;
  }
  EXPECT_EQ(d.stats().skipped_bytes, 5000u);
  EXPECT_LE(rounds, 11);
}

TEST(FrameSample, RawUnitsExactly) {
  const DeviceSample s = to_device_sample(golden_dual(), DeviceId::kThighLeft, 123456789);
  EXPECT_EQ(s.stamp_ns, 123456789);
  EXPECT_EQ(s.seq, 0xFFFF);
  EXPECT_EQ(s.device, DeviceId::kThighLeft);
  EXPECT_TRUE(s.has_chip2);
  EXPECT_EQ(s.chip1.accel[2], 8192.0);
  EXPECT_EQ(s.chip1.gyro[1], -131.0);
  EXPECT_EQ(s.chip2.accel[2], -8192.0);
  EXPECT_EQ(s.chip2.temperature, 340.0);
  EXPECT_EQ(s.chip2.gyro[2], -1.0);
  const DeviceSample one = to_device_sample(golden_single(), DeviceId::kTorso, 1);
  EXPECT_FALSE(one.has_chip2);
  EXPECT_EQ(one.chip1.gyro[1], -32768.0);
  EXPECT_EQ(one.chip2.accel[2], 0.0);
}

TEST(DeviceClock, FollowsTheLeastDelayedFrame) {
  DeviceClock clock(0.0);
  // Device ticks every 1000 us; host receives with a delay of 1 ms, 3 ms, 5 ms, 1 ms, 2 ms.
  const std::int64_t base = 1'000'000'000;
  const std::int64_t delays_ns[] = {1'000'000, 3'000'000, 5'000'000, 1'000'000, 2'000'000};
  std::int64_t prev = 0;
  for (int i = 0; i < 5; ++i) {
    const std::uint32_t dev_us = 500 + 1000u * static_cast<std::uint32_t>(i);
    const std::int64_t host = base + 1'000'000LL * i + delays_ns[i];
    const std::int64_t stamp = clock.to_host_ns(dev_us, host);
    EXPECT_GT(stamp, prev);
    EXPECT_LE(stamp, host);
    prev = stamp;
    EXPECT_EQ(stamp, base + 1'000'000LL * i + 1'000'000);
  }
}

TEST(DeviceClock, LateFirstFrameNeverMakesStampsGoBackward) {
  DeviceClock clock(0.0);
  const std::int64_t first = clock.to_host_ns(0, 10'000'000);     // 5 ms late
  const std::int64_t second = clock.to_host_ns(1000, 6'000'000);  // on time
  EXPECT_EQ(first, 10'000'000);
  EXPECT_EQ(second, first + 1);
  const std::int64_t later = clock.to_host_ns(10'000, 15'000'000);  // on time: offset learnt
  EXPECT_EQ(later, 15'000'000);
}

TEST(DeviceClock, UnwrapsThe32BitMicrosecondCounter) {
  DeviceClock clock(0.0);
  const std::int64_t host0 = 5'000'000'000;
  clock.to_host_ns(0xFFFFFC18u, host0);  // 1000 us before the wrap
  const std::int64_t s = clock.to_host_ns(0x000003E8u, host0 + 2'000'000);
  EXPECT_EQ(s, host0 + 2'000'000);
  EXPECT_EQ(clock.restarts(), 0u);
}

TEST(DeviceClock, BackwardDeviceClockRestartsMappingMonotonically) {
  DeviceClock clock(0.0);
  clock.to_host_ns(1'000'000, 10'000'000);
  const std::int64_t a = clock.to_host_ns(1'001'000, 11'000'000);
  const std::int64_t b = clock.to_host_ns(0, 10'500'000);  // host clock "earlier" cannot go back
  EXPECT_EQ(clock.restarts(), 1u);
  EXPECT_GT(b, a);
}

}  // namespace
}  // namespace hesa::imu

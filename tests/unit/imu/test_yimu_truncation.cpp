// The decoder against frames cut short whose missing tail is filled by the next frame's first
// bytes so that the CRC still matches (docs/yimu-protocol.md, "Frames cut short"): the cut
// frame must be rejected and counted, the next frame decoded; a genuine frame that merely ends
// in 0xA5 must be accepted no later than the next byte, or when the stream goes quiet.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "drivers/imu/yimu_decoder.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes bytes_of(const YimuFrame& f) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  const std::size_t n = encode(f, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

void append(Bytes& out, const Bytes& b, std::size_t count) {
  out.insert(out.end(), b.begin(), b.begin() + static_cast<std::ptrdiff_t>(count));
}
void append(Bytes& out, const Bytes& b) { append(out, b, b.size()); }

YimuFrame make_frame(std::uint16_t seq, bool dual, std::uint32_t time_us) {
  YimuFrame f;
  f.device_id = 3;
  f.flags = dual ? kFlagChip2Present : 0;
  f.seq = seq;
  f.device_time_us = time_us;
  for (std::size_t k = 0; k < 3; ++k) {
    f.chip1.accel[k] = static_cast<std::int16_t>(seq * 7 + k);
    f.chip1.gyro[k] = static_cast<std::int16_t>(-seq * 3 + k);
    if (dual) {
      f.chip2.accel[k] = static_cast<std::int16_t>(-f.chip1.accel[k]);
      f.chip2.gyro[k] = static_cast<std::int16_t>(-f.chip1.gyro[k]);
    }
  }
  f.chip1.temperature = -1000;
  if (dual) f.chip2.temperature = -995;
  return f;
}

/// Whether the bytes are a complete frame with a matching CRC (what the decoder checks first).
bool crc_matches(const Bytes& candidate) {
  const std::size_t n = candidate.size();
  const std::uint16_t crc = crc16_ccitt(
      std::span<const std::uint8_t>(candidate.data() + kLengthOffset, n - kLengthOffset - 2));
  return crc == static_cast<std::uint16_t>((candidate[n - 2] << 8) | candidate[n - 1]);
}

/// A frame `f` (its device time varied from `f.device_time_us` up) such that its first
/// n - cut bytes followed by the first `cut` bytes of `next` have a matching CRC.
YimuFrame frame_whose_cut_matches(YimuFrame f, std::size_t cut, const Bytes& next) {
  for (std::uint32_t tries = 0; tries < (1u << 24); ++tries, ++f.device_time_us) {
    const Bytes b = bytes_of(f);
    Bytes candidate;
    append(candidate, b, b.size() - cut);
    append(candidate, next, cut);
    if (crc_matches(candidate)) return f;
  }
  ADD_FAILURE() << "no frame found for cut " << cut;
  return f;
}

std::vector<YimuFrame> decode(YimuDecoder& d, const Bytes& bytes, std::size_t chunk) {
  std::vector<YimuFrame> out;
  YimuFrame f;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min(chunk, bytes.size() - at);
    const std::size_t took = d.feed(std::span<const std::uint8_t>(bytes.data() + at, n));
    EXPECT_GT(took, 0u);
    at += took;
    while (d.next(f)) out.push_back(f);
  }
  return out;
}

TEST(YimuTruncation, FrameCutByItsCrcLowByteCompletedByTheNextSyncIsRejected) {
  const YimuFrame before = make_frame(10, true, 5000);
  const YimuFrame next = make_frame(12, true, 7000);
  const Bytes next_bytes = bytes_of(next);
  const YimuFrame cut = frame_whose_cut_matches(make_frame(11, true, 6000), 1, next_bytes);
  const Bytes cut_bytes = bytes_of(cut);
  ASSERT_EQ(cut_bytes.back(), kSync0);  // its CRC low byte is the sync byte that follows
  Bytes stream = bytes_of(before);
  append(stream, cut_bytes, cut_bytes.size() - 1);
  append(stream, next_bytes);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{41},
                            std::size_t{43}, stream.size()}) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    YimuDecoder d;
    const auto out = decode(d, stream, chunk);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0], before);
    EXPECT_EQ(out[1], next);
    EXPECT_EQ(d.stats().truncated, 1u);
    EXPECT_EQ(d.stats().lost, 1u);
    EXPECT_EQ(d.stats().skipped_bytes, cut_bytes.size() - 1);
    EXPECT_EQ(d.buffered(), 0u);
  }
}

TEST(YimuTruncation, EveryCutLengthWhoseCrcMatchesByChanceIsRejected) {
  // Cut by 2 (the CRC is 0xA55A), by 3..30 (the CRC bytes and part of the body come from the
  // next frame): the next frame's header lies inside the candidate.
  const YimuFrame before = make_frame(100, false, 1);
  const YimuFrame next = make_frame(102, true, 900);
  const Bytes next_bytes = bytes_of(next);
  for (std::size_t cut : {2u, 3u, 4u, 5u, 6u, 7u, 12u, 20u, 30u}) {
    SCOPED_TRACE("cut " + std::to_string(cut));
    const YimuFrame bad = frame_whose_cut_matches(make_frame(101, true, 20'000), cut, next_bytes);
    const Bytes bad_bytes = bytes_of(bad);
    Bytes stream = bytes_of(before);
    append(stream, bad_bytes, bad_bytes.size() - cut);
    Bytes candidate(stream.end() - static_cast<std::ptrdiff_t>(bad_bytes.size() - cut),
                    stream.end());
    append(candidate, next_bytes, cut);
    ASSERT_TRUE(crc_matches(candidate));  // the CRC alone would accept it
    append(stream, next_bytes);
    for (std::size_t chunk : {std::size_t{1}, std::size_t{5}, stream.size()}) {
      YimuDecoder d;
      const auto out = decode(d, stream, chunk);
      ASSERT_EQ(out.size(), 2u) << "chunk " << chunk;
      EXPECT_EQ(out[0], before);
      EXPECT_EQ(out[1], next);
      EXPECT_EQ(d.stats().truncated, 1u);
      EXPECT_EQ(d.stats().lost, 1u);
    }
  }
}

TEST(YimuTruncation, GenuineFrameEndingInA5IsAcceptedWithTheNextByte) {
  // A genuine frame whose CRC low byte is 0xA5.
  YimuFrame a = make_frame(50, true, 42);
  while (bytes_of(a).back() != kSync0) ++a.device_time_us;
  const YimuFrame b = make_frame(51, false, a.device_time_us + 1000);
  Bytes stream = bytes_of(a);
  const std::size_t a_len = stream.size();
  append(stream, bytes_of(b));
  ASSERT_NE(stream.back(), kSync0);
  YimuDecoder d;
  YimuFrame f;
  std::vector<std::size_t> got_at;
  std::vector<YimuFrame> got;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    ASSERT_EQ(d.feed(std::span<const std::uint8_t>(&stream[i], 1)), 1u);
    while (d.next(f)) {
      got.push_back(f);
      got_at.push_back(i);
    }
    if (i == a_len - 1) {
      EXPECT_TRUE(d.holding());  // its last byte could start a header
    }
    if (i == a_len) {
      EXPECT_FALSE(d.holding());
    }
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got_at[0], a_len);  // decided by b's first byte, not later
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(got_at[1], stream.size() - 1);
  EXPECT_EQ(d.stats().truncated, 0u);
  EXPECT_EQ(d.stats().crc_errors, 0u);
  EXPECT_EQ(d.stats().skipped_bytes, 0u);
}

TEST(YimuTruncation, HeldFrameIsReleasedWhenTheStreamGoesQuiet) {
  YimuFrame a = make_frame(7, true, 1);
  while (bytes_of(a).back() != kSync0) ++a.device_time_us;
  YimuDecoder d;
  YimuFrame f;
  EXPECT_FALSE(d.release_held(f));  // nothing buffered
  const Bytes bytes = bytes_of(a);
  EXPECT_TRUE(decode(d, bytes, bytes.size()).empty());
  EXPECT_TRUE(d.holding());
  ASSERT_TRUE(d.release_held(f));
  EXPECT_EQ(f, a);
  EXPECT_FALSE(d.holding());
  EXPECT_FALSE(d.release_held(f));
  EXPECT_EQ(d.buffered(), 0u);

  // The stream pauses one byte (0x5A) after a frame ending in 0xA5: a header may begin at
  // that last byte and is still undecided; quiet, the frame is accepted on what is there.
  const YimuFrame b = make_frame(8, true, a.device_time_us + 1000);
  YimuFrame c = make_frame(9, true, 1);
  while (bytes_of(c).back() != kSync0) ++c.device_time_us;
  Bytes stream = bytes_of(c);
  stream.push_back(kSync1);  // c's last byte A5 + 5A: a header may begin there
  YimuDecoder d2;
  EXPECT_TRUE(decode(d2, stream, stream.size()).empty());
  EXPECT_TRUE(d2.holding());
  ASSERT_TRUE(d2.release_held(f));
  EXPECT_EQ(f, c);
  EXPECT_EQ(d2.buffered(), 1u);  // the 5A stays; it is skipped when the next bytes arrive
  const auto out = decode(d2, bytes_of(b), kMaxFrameBytes);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], b);
  EXPECT_EQ(d2.stats().skipped_bytes, 1u);
  EXPECT_EQ(d2.stats().truncated, 0u);
}

TEST(YimuTruncation, IncompleteFrameIsNotReleased) {
  const Bytes bytes = bytes_of(make_frame(1, true, 1));
  YimuDecoder d;
  EXPECT_TRUE(decode(d, Bytes(bytes.begin(), bytes.end() - 1), bytes.size()).empty());
  EXPECT_FALSE(d.holding());
  YimuFrame f;
  EXPECT_FALSE(d.release_held(f));
  EXPECT_EQ(d.buffered(), bytes.size() - 1);
}

// Random streams: every frame has a random size and content, a quarter of them end in 0xA5;
// corruption events (bit flips, cuts of 1..n-1 bytes, half of them by exactly one byte) are
// each followed by a good frame; garbage comes between good frames; the bytes arrive in random
// chunks and the stream goes quiet at random frame boundaries. Every good frame must arrive in
// order and unchanged, nothing else, and the sequence accounting must match the plan.
TEST(YimuTruncation, RandomCutsAndFlipsNeverLoseAGoodFrameNorPassABadOne) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    auto uniform = [&](std::size_t lo, std::size_t hi) {
      return std::uniform_int_distribution<std::size_t>(lo, hi)(rng);
    };
    constexpr std::uint16_t kSlots = 6000;
    Bytes stream;
    std::vector<std::size_t> quiet_after;  // stream offsets where the device pauses
    std::vector<YimuFrame> want;
    std::uint64_t corrupted = 0, cut_by_one_a5 = 0;
    bool previous_corrupted = false;
    for (std::uint16_t seq = 0; seq < kSlots; ++seq) {
      YimuFrame f = make_frame(seq, uniform(0, 1) == 1, static_cast<std::uint32_t>(rng()));
      f.chip1.accel[0] = static_cast<std::int16_t>(rng());
      if (f.has_chip2()) f.chip2.gyro[2] = static_cast<std::int16_t>(rng());
      if (uniform(0, 3) == 0) {
        while (bytes_of(f).back() != kSync0) ++f.device_time_us;
      }
      Bytes b = bytes_of(f);
      const bool corrupt = seq > 0 && seq + 1 < kSlots && !previous_corrupted && uniform(0, 3) == 0;
      if (corrupt) {
        ++corrupted;
        if (uniform(0, 2) == 0) {
          const std::size_t bit = uniform(kHeaderBytes * 8, b.size() * 8 - 1);
          b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] ^ (1u << (bit % 8)));
        } else {
          const std::size_t cut = uniform(0, 1) == 0 ? 1 : uniform(1, b.size() - 1);
          if (cut == 1 && b.back() == kSync0) ++cut_by_one_a5;
          b.resize(b.size() - cut);
        }
      } else {
        if (!previous_corrupted && uniform(0, 9) == 0) {
          const std::size_t n = uniform(1, 60);
          for (std::size_t k = 0; k < n; ++k) stream.push_back(static_cast<std::uint8_t>(rng()));
        }
        want.push_back(f);
      }
      append(stream, b);
      if (!corrupt && uniform(0, 4) == 0) quiet_after.push_back(stream.size());
      previous_corrupted = corrupt;
    }
    ASSERT_GT(cut_by_one_a5, 20u);  // the case of interest occurs often enough to matter

    YimuDecoder d;
    std::vector<YimuFrame> got;
    YimuFrame f;
    std::size_t at = 0, q = 0;
    while (at < stream.size()) {
      std::size_t until = std::min(stream.size(), at + uniform(1, 300));
      if (q < quiet_after.size() && quiet_after[q] < until) until = quiet_after[q];
      while (at < until) {
        at += d.feed(std::span<const std::uint8_t>(stream.data() + at, until - at));
        while (d.next(f)) got.push_back(f);
      }
      if (q < quiet_after.size() && at == quiet_after[q]) {
        ++q;
        while (d.release_held(f)) got.push_back(f);
      }
    }
    while (d.release_held(f)) got.push_back(f);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(got[i], want[i]) << "frame " << i << " seq " << want[i].seq;
    }
    EXPECT_EQ(d.stats().lost, corrupted);
    EXPECT_EQ(d.stats().frames, want.size());
    EXPECT_GE(d.stats().truncated, cut_by_one_a5);
  }
}

}  // namespace
}  // namespace hesa::imu

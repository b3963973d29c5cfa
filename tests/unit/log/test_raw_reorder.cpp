// RawReorderBuffer: a live run's samples into raw-log v1 order, and what happens to a sample
// that arrives behind rows already written (overload).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "drivers/log/raw_reorder.hpp"

namespace hesa::log {
namespace {

DeviceSample at(std::int64_t t_ns, DeviceId d, std::uint16_t seq = 0) {
  DeviceSample s;
  s.stamp_ns = t_ns;
  s.device = d;
  s.seq = seq;
  return s;
}

struct Sink {
  std::vector<DeviceSample> written;
  std::vector<std::int64_t> late_ns;
  std::vector<std::int64_t> late_stamps;
};

constexpr std::int64_t kMs = 1'000'000;

/// One tick at tick_ns: its samples, then the release.
void tick(RawReorderBuffer& b, std::int64_t tick_ns, std::vector<DeviceSample> samples, Sink& k) {
  b.add_tick(samples, tick_ns);
  b.release([&](const DeviceSample& s) { k.written.push_back(s); },
            [&](const DeviceSample& s, std::int64_t late) {
              k.late_ns.push_back(late);
              k.late_stamps.push_back(s.stamp_ns);
            });
}

TEST(RawReorderBuffer, OrdersAcrossTicksWithinTheHoldAndKeepsEachDevicesOrder) {
  RawReorderBuffer b(20 * kMs);
  Sink k;
  // Tick at 10 ms: thigh_left's sample stamped 9 ms; torso's 8 ms sample only comes with the
  // next tick (drained late), with two samples of equal stamps.
  tick(b, 10 * kMs, {at(9 * kMs, DeviceId::kThighLeft)}, k);
  EXPECT_TRUE(k.written.empty());  // nothing is 20 ms old yet
  tick(b, 11 * kMs,
       {at(8 * kMs, DeviceId::kTorso), at(12 * kMs, DeviceId::kTorso, 1),
        at(12 * kMs, DeviceId::kThighRight)},
       k);
  EXPECT_TRUE(k.written.empty());
  tick(b, 40 * kMs, {}, k);
  ASSERT_EQ(k.written.size(), 4u);
  EXPECT_EQ(k.written[0].stamp_ns, 8 * kMs);
  EXPECT_EQ(k.written[1].stamp_ns, 9 * kMs);
  // Equal stamps: the order they were added in (torso's, then thigh_right's).
  EXPECT_EQ(k.written[2].device, DeviceId::kTorso);
  EXPECT_EQ(k.written[3].device, DeviceId::kThighRight);
  EXPECT_TRUE(k.late_ns.empty());
  EXPECT_EQ(b.late_samples(), 0u);
  EXPECT_EQ(b.hold_ns(), 20 * kMs);
}

TEST(RawReorderBuffer, ASampleLaterThanTheHoldIsLeftOutCountedAndRaisesTheHold) {
  RawReorderBuffer b(20 * kMs);
  Sink k;
  tick(b, 101 * kMs, {at(100 * kMs, DeviceId::kTorso)}, k);
  tick(b, 130 * kMs, {}, k);  // written: 100 ms
  ASSERT_EQ(k.written.size(), 1u);
  // A stall: thigh_left's 65 ms sample comes only with the 132 ms tick: 67 ms old, 35 ms behind
  // the written row.
  tick(b, 132 * kMs, {at(65 * kMs, DeviceId::kThighLeft), at(131 * kMs, DeviceId::kTorso)}, k);
  ASSERT_EQ(k.late_ns.size(), 1u);
  EXPECT_EQ(k.late_ns[0], 35 * kMs);
  EXPECT_EQ(k.late_stamps[0], 65 * kMs);
  EXPECT_EQ(b.late_samples(), 1u);
  EXPECT_EQ(b.late_max_ns(), 35 * kMs);
  EXPECT_EQ(b.hold_ns(), 134 * kMs);  // twice its age on arrival
  // The log goes on in order: the 131 ms sample is written once it is 134 ms old.
  tick(b, 264 * kMs, {}, k);
  EXPECT_EQ(k.written.size(), 1u);
  tick(b, 266 * kMs, {}, k);
  ASSERT_EQ(k.written.size(), 2u);
  EXPECT_EQ(k.written[1].stamp_ns, 131 * kMs);
  // With the raised hold, the next stall of the same size loses nothing: the 240 ms sample is
  // still held at the 300 ms tick (with the old 20 ms hold it would have been written) when
  // thigh_left's 233 ms sample comes 67 ms late.
  tick(b, 241 * kMs, {at(240 * kMs, DeviceId::kTorso)}, k);
  tick(b, 300 * kMs, {at(233 * kMs, DeviceId::kThighLeft)}, k);
  tick(b, 400 * kMs, {}, k);
  EXPECT_EQ(b.late_samples(), 1u);
  ASSERT_EQ(k.written.size(), 4u);
  EXPECT_EQ(k.written[2].stamp_ns, 233 * kMs);
  EXPECT_EQ(k.written[3].stamp_ns, 240 * kMs);
  for (std::size_t i = 1; i < k.written.size(); ++i) {
    EXPECT_LE(k.written[i - 1].stamp_ns, k.written[i].stamp_ns);
  }
}

TEST(RawReorderBuffer, TheHoldIsCappedAndReleaseAllEmptiesIt) {
  RawReorderBuffer b(20 * kMs);
  Sink k;
  tick(b, 10'000 * kMs, {at(10'000 * kMs, DeviceId::kTorso)}, k);
  tick(b, 10'030 * kMs, {}, k);
  tick(b, 10'032 * kMs, {at(1'000 * kMs, DeviceId::kThighRight), at(10'031 * kMs, DeviceId::kTorso)},
       k);
  EXPECT_EQ(b.late_samples(), 1u);
  EXPECT_EQ(b.late_max_ns(), 9'000 * kMs);
  EXPECT_EQ(b.hold_ns(), RawReorderBuffer::kMaxHoldNs);
  EXPECT_EQ(b.held(), 1u);
  b.release_all([&](const DeviceSample& s) { k.written.push_back(s); },
                [&](const DeviceSample&, std::int64_t) { ADD_FAILURE() << "not late"; });
  EXPECT_EQ(b.held(), 0u);
  ASSERT_EQ(k.written.size(), 2u);
  EXPECT_EQ(k.written[1].stamp_ns, 10'031 * kMs);
}

TEST(RawReorderBuffer, TheDefaultHoldAbsorbsAStallOfTensOfMilliseconds) {
  RawReorderBuffer b;  // 100 ms
  Sink k;
  // 500 Hz torso samples every tick; thigh_left's samples of 60 ms come only after a stall.
  std::vector<DeviceSample> stalled;
  for (std::int64_t t = 0; t <= 300 * kMs; t += 2 * kMs) {
    std::vector<DeviceSample> batch{at(t, DeviceId::kTorso)};
    if (t >= 100 * kMs && t < 160 * kMs) {
      stalled.push_back(at(t, DeviceId::kThighLeft));
    } else {
      if (t == 160 * kMs) batch.insert(batch.end(), stalled.begin(), stalled.end());
      batch.push_back(at(t, DeviceId::kThighLeft));
    }
    tick(b, t, batch, k);
  }
  b.release_all([&](const DeviceSample& s) { k.written.push_back(s); },
                [&](const DeviceSample&, std::int64_t) { ADD_FAILURE() << "not late"; });
  EXPECT_EQ(b.late_samples(), 0u);
  EXPECT_EQ(k.written.size(), 2u * 151u);
  for (std::size_t i = 1; i < k.written.size(); ++i) {
    ASSERT_LE(k.written[i - 1].stamp_ns, k.written[i].stamp_ns) << i;
  }
}

}  // namespace
}  // namespace hesa::log

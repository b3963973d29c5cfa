// A generated yIMU stream for the pty tests and benchmarks: per frame slot (1 ms of device
// time) what the "device" does: send a good frame, a corrupted one, a truncated one, garbage,
// a duplicate, bytes at the wrong baud, or nothing while unplugged.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu::testing {

enum class Slot : std::uint8_t {
  kGood,
  kGarbageThenGood,  ///< 1..100 random bytes, then the good frame
  kGoodThenDuplicate,
  kBitFlip,    ///< one bit flipped at offset >= 6 (seq, time, payload or CRC): CRC error
  kTruncated,  ///< only the first 1..41 bytes
  kWrongBaud,  ///< part of a segment sent at 115200 while the host listens at 921600
  kUnplugged,  ///< device runs on while unplugged: nothing arrives
};

/// The frame of slot `i` of device `device_id` (chip values are a function of i).
inline YimuFrame frame_for(std::uint8_t device_id, std::uint32_t i) {
  YimuFrame f;
  f.device_id = device_id;
  f.flags = kFlagChip2Present;
  f.seq = static_cast<std::uint16_t>(i & 0xFFFFu);
  f.device_time_us = 7'000'000u * device_id + 1000u * i;
  const double t = 0.001 * i;
  auto s16 = [](double v) { return static_cast<std::int16_t>(std::lround(v)); };
  f.chip1.accel = {s16(800.0 * std::sin(6.0 * t)), s16(8192.0 + 400.0 * std::cos(6.0 * t)),
                   s16(static_cast<double>(i % 97) - 48.0)};
  f.chip1.temperature = s16(-1000.0 + static_cast<double>(device_id));
  f.chip1.gyro = {s16(3000.0 * std::sin(6.0 * t)), s16(static_cast<double>(i % 13)),
                  s16(-static_cast<double>(i % 7))};
  f.chip2.accel = {f.chip1.accel[0], static_cast<std::int16_t>(-f.chip1.accel[1]),
                   static_cast<std::int16_t>(-f.chip1.accel[2])};
  f.chip2.temperature = static_cast<std::int16_t>(f.chip1.temperature + 5);
  f.chip2.gyro = {f.chip1.gyro[0], static_cast<std::int16_t>(-f.chip1.gyro[1]),
                  static_cast<std::int16_t>(-f.chip1.gyro[2])};
  return f;
}

struct StreamPlan {
  std::vector<Slot> slots;
  std::vector<std::uint32_t> good;  ///< slots whose frame must arrive, in order
  std::uint64_t bit_flips = 0, truncated = 0, wrong_baud = 0, unplugged = 0, duplicates = 0,
                garbage_bursts = 0;
  std::uint32_t unplug_at = 0;  ///< first kUnplugged slot
  std::uint64_t not_delivered() const { return bit_flips + truncated + wrong_baud + unplugged; }
};

/// `n` slots; one wrong-baud segment of 200 slots at n/4 + 300, one unplug of 50 slots at
/// `unplug_at` (a multiple of the writer's chunk), and random single-slot events elsewhere.
inline StreamPlan make_plan(std::uint32_t n, std::uint32_t unplug_at, std::uint64_t seed) {
  StreamPlan p;
  p.slots.assign(n, Slot::kGood);
  p.unplug_at = unplug_at;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pct(0, 9999);
  for (std::uint32_t i = 1; i < n; ++i) {
    const int r = pct(rng);
    if (r < 100)
      p.slots[i] = Slot::kBitFlip;  // 1 %
    else if (r < 150)
      p.slots[i] = Slot::kTruncated;  // 0.5 %
    else if (r < 200)
      p.slots[i] = Slot::kGarbageThenGood;  // 0.5 %
    else if (r < 210)
      p.slots[i] = Slot::kGoodThenDuplicate;  // 0.1 %
  }
  const std::uint32_t baud_at = n / 4 + 300;
  for (std::uint32_t i = baud_at; i < baud_at + 200 && i < n; ++i) p.slots[i] = Slot::kWrongBaud;
  for (std::uint32_t i = unplug_at; i < unplug_at + 50 && i < n; ++i) p.slots[i] = Slot::kUnplugged;
  for (std::uint32_t i = 0; i < n; ++i) {
    switch (p.slots[i]) {
      case Slot::kGood:
        p.good.push_back(i);
        break;
      case Slot::kGarbageThenGood:
        p.good.push_back(i);
        ++p.garbage_bursts;
        break;
      case Slot::kGoodThenDuplicate:
        p.good.push_back(i);
        ++p.duplicates;
        break;
      case Slot::kBitFlip:
        ++p.bit_flips;
        break;
      case Slot::kTruncated:
        ++p.truncated;
        break;
      case Slot::kWrongBaud:
        ++p.wrong_baud;
        break;
      case Slot::kUnplugged:
        ++p.unplugged;
        break;
    }
  }
  return p;
}

/// The bytes a UART listening at rx_baud receives when 8N1 bytes are sent at tx_baud, back to
/// back, simulated at the bit level (start-bit edge detection, mid-bit sampling; framing
/// errors deliver the byte as sampled).
inline std::vector<std::uint8_t> uart_resample(const std::vector<std::uint8_t>& tx, double tx_baud,
                                               double rx_baud) {
  const std::size_t nbits = tx.size() * 10;
  auto level = [&](double t) -> int {
    if (t < 0) return 1;
    const auto bit = static_cast<std::size_t>(t * tx_baud);
    if (bit >= nbits) return 1;
    const std::size_t pos = bit % 10;
    if (pos == 0) return 0;
    if (pos == 9) return 1;
    return (tx[bit / 10] >> (pos - 1)) & 1;
  };
  const double rx_bit = 1.0 / rx_baud;
  const double step = std::min(1.0 / tx_baud, rx_bit) / 4.0;
  const double end = static_cast<double>(nbits) / tx_baud;
  std::vector<std::uint8_t> out;
  double t = 0.0;
  while (t < end) {
    if (level(t) == 1) {
      t += step;
      continue;
    }
    std::uint8_t b = 0;
    for (int k = 0; k < 8; ++k) {
      if (level(t + (1.5 + k) * rx_bit) != 0) b = static_cast<std::uint8_t>(b | (1u << k));
    }
    out.push_back(b);
    t += 9.5 * rx_bit;
    while (t < end && level(t) == 0) t += step;
  }
  return out;
}

/// Appends the bytes of slots [begin, end) (the kUnplugged ones produce nothing). When
/// `headed_cuts` is given, the kTruncated slots that keep a whole header (>= kHeaderBytes
/// bytes, so the decoder must check and reject them once more bytes follow) are appended to it.
inline void append_slots(const StreamPlan& p, std::uint8_t device_id, std::uint32_t begin,
                         std::uint32_t end, std::mt19937_64& rng, std::vector<std::uint8_t>& out,
                         std::vector<std::uint32_t>* headed_cuts = nullptr) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  std::vector<std::uint8_t> wrong_baud;
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::size_t n = encode(frame_for(device_id, i), buf);
    auto put = [&](std::size_t count) {
      out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(count));
    };
    switch (p.slots[i]) {
      case Slot::kGood:
        put(n);
        break;
      case Slot::kGarbageThenGood: {
        const auto len = std::uniform_int_distribution<int>(1, 100)(rng);
        for (int k = 0; k < len; ++k) out.push_back(static_cast<std::uint8_t>(rng() & 0xFFu));
        put(n);
        break;
      }
      case Slot::kGoodThenDuplicate:
        put(n);
        put(n);
        break;
      case Slot::kBitFlip: {
        const auto bit = std::uniform_int_distribution<std::size_t>(6 * 8, n * 8 - 1)(rng);
        buf[bit / 8] = static_cast<std::uint8_t>(buf[bit / 8] ^ (1u << (bit % 8)));
        put(n);
        break;
      }
      case Slot::kTruncated: {
        const std::size_t kept = std::uniform_int_distribution<std::size_t>(1, n - 1)(rng);
        if (headed_cuts != nullptr && kept >= kHeaderBytes) headed_cuts->push_back(i);
        put(kept);
        break;
      }
      case Slot::kWrongBaud:
        wrong_baud.insert(wrong_baud.end(), buf.begin(),
                          buf.begin() + static_cast<std::ptrdiff_t>(n));
        if (i + 1 == end || p.slots[i + 1] != Slot::kWrongBaud) {
          const auto junk = uart_resample(wrong_baud, 115200.0, 921600.0);
          out.insert(out.end(), junk.begin(), junk.end());
          wrong_baud.clear();
        }
        break;
      case Slot::kUnplugged:
        break;
    }
  }
}

}  // namespace hesa::imu::testing

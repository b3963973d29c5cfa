// yIMU driver benchmarks: decode/encode cost per frame, and the frame rate the serial path
// (pty -> SerialReader -> SPSC queue -> consumer) sustains when the bytes come as fast as the
// kernel tty takes them.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "drivers/imu/device_health.hpp"
#include "drivers/imu/pty_device.hpp"
#include "drivers/imu/serial_reader.hpp"
#include "drivers/imu/yimu_decoder.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {
namespace {

YimuFrame make_frame(std::uint32_t i, bool dual) {
  YimuFrame f;
  f.device_id = 1;
  f.flags = dual ? kFlagChip2Present : 0;
  f.seq = static_cast<std::uint16_t>(i);
  f.device_time_us = 1000u * i;
  for (std::size_t k = 0; k < 3; ++k) {
    f.chip1.accel[k] = static_cast<std::int16_t>(i * 7 + k);
    f.chip1.gyro[k] = static_cast<std::int16_t>(i * 3 - k);
    f.chip2.accel[k] = static_cast<std::int16_t>(-f.chip1.accel[k]);
    f.chip2.gyro[k] = static_cast<std::int16_t>(-f.chip1.gyro[k]);
  }
  return f;
}

std::vector<std::uint8_t> make_stream(std::size_t frames, bool dual, double garbage_share) {
  std::vector<std::uint8_t> out;
  std::mt19937 rng(5);
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  for (std::uint32_t i = 0; i < frames; ++i) {
    const std::size_t n = encode(make_frame(i, dual), buf);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    if (garbage_share > 0.0 && std::uniform_real_distribution<double>(0, 1)(rng) < garbage_share) {
      for (int k = 0; k < 20; ++k) out.push_back(static_cast<std::uint8_t>(rng()));
    }
  }
  return out;
}

void decode_stream(benchmark::State& state, bool dual, double garbage_share) {
  constexpr std::size_t kFrames = 1000;
  const auto stream = make_stream(kFrames, dual, garbage_share);
  std::uint64_t frames = 0;
  for (auto _ : state) {
    YimuDecoder d;
    YimuFrame f;
    std::size_t at = 0;
    while (at < stream.size()) {
      at += d.feed(std::span<const std::uint8_t>(stream.data() + at,
                                                 std::min<std::size_t>(256, stream.size() - at)));
      while (d.next(f)) {
        benchmark::DoNotOptimize(f);
        ++frames;
      }
    }
    // End of the stream: a last frame held for its look-ahead byte is released.
    while (d.release_held(f)) {
      benchmark::DoNotOptimize(f);
      ++frames;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
  state.counters["ns_per_frame"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_DecodeDualChipFrame(benchmark::State& state) { decode_stream(state, true, 0.0); }
void BM_DecodeSingleChipFrame(benchmark::State& state) { decode_stream(state, false, 0.0); }
void BM_DecodeDualChipWith10PercentGarbage(benchmark::State& state) {
  decode_stream(state, true, 0.1);
}

void BM_EncodeDualChipFrame(benchmark::State& state) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  std::uint32_t i = 0;
  for (auto _ : state) {
    const YimuFrame f = make_frame(i++, true);
    benchmark::DoNotOptimize(encode(f, buf));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

/// Frames per second through a real kernel tty into the queue, the writer never pausing.
void BM_PtySerialPathFramesPerSecond(benchmark::State& state) {
  const auto frames_per_round = static_cast<std::size_t>(state.range(0));
  const auto stream = make_stream(frames_per_round, true, 0.0);
  char tmpl[] = "/tmp/hesa_imu_bench_XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  const std::string link = dir + "/yimu";
  PtyDevice pty;
  pty.plug(link, 1000000);
  DeviceChannel channel;
  SerialReaderConfig cfg;
  cfg.port = link;
  cfg.baud = 1000000;
  SerialReader reader(cfg, channel);
  reader.start();
  while (channel.health.connects.load() == 0) std::this_thread::yield();
  std::uint64_t popped = 0;
  std::uint64_t total = 0;
  // Bursts of 512 frames (21.5 KB), each drained before the next: nothing is dropped, so the
  // figure is frames delivered to the consumer per second of wall time.
  constexpr std::size_t kBurst = 512;
  for (auto _ : state) {
    for (std::size_t at = 0; at < frames_per_round; at += kBurst) {
      const std::size_t n = std::min(kBurst, frames_per_round - at);
      pty.write(
          std::span<const std::uint8_t>(stream.data() + at * kMaxFrameBytes, n * kMaxFrameBytes));
      DeviceSample s;
      const std::uint64_t target = popped + n;
      while (popped < target) {
        if (channel.queue.try_pop(s)) {
          ++popped;
        } else {
          std::this_thread::yield();
        }
      }
    }
    total += frames_per_round;
  }
  reader.stop();
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
  state.counters["queue_drops"] = static_cast<double>(channel.health.queue_drops.load());
  state.counters["lost"] = static_cast<double>(channel.health.lost.load());
  pty.unplug();
  ::rmdir(dir.c_str());
}

BENCHMARK(BM_DecodeDualChipFrame);
BENCHMARK(BM_DecodeSingleChipFrame);
BENCHMARK(BM_DecodeDualChipWith10PercentGarbage);
BENCHMARK(BM_EncodeDualChipFrame);
BENCHMARK(BM_PtySerialPathFramesPerSecond)
    ->Arg(20000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hesa::imu

// The serial path through a real kernel tty (a pseudo-terminal pair): a writer thread per
// device plays a generated 10-minute, 1 kHz stream (device timestamps carry the timing; the
// bytes go as fast as the pty takes them) with garbage, corrupted and truncated frames,
// duplicates, a wrong-baud segment and an unplug/replug; the SerialReader decodes it, and a
// consumer thread standing in for the control thread checks every sample.
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "drivers/imu/device_health.hpp"
#include "drivers/imu/frame_sample.hpp"
#include "drivers/imu/pty_device.hpp"
#include "drivers/imu/serial_port.hpp"
#include "drivers/imu/serial_reader.hpp"
#include "tests/integration/imu/stream_plan.hpp"

namespace hesa::imu {
namespace {

using testing::make_plan;
using testing::StreamPlan;

std::string temp_dir() {
  char tmpl[] = "/tmp/hesa_imu_pty_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  if (d == nullptr) throw std::runtime_error("mkdtemp failed");
  return d;
}

/// Waits (yielding, no sleep) until pred() or a generous deadline; false on the deadline.
template <typename Pred>
bool wait_for(Pred pred, double deadline_s = 60.0) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(deadline_s));
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(SerialPort, SetsTheHighBaudRatesOnARealTty) {
  PtyDevice dev;
  const std::string dir = temp_dir();
  dev.plug(dir + "/yimu");
  for (std::uint32_t baud : {115200u, 921600u, 1000000u}) {
    SerialPort port;
    ASSERT_EQ(port.open(dir + "/yimu", baud), 0) << baud;
    termios tio{};
    ASSERT_EQ(::tcgetattr(port.fd(), &tio), 0);
    const speed_t want = baud == 115200u ? B115200 : baud == 921600u ? B921600 : B1000000;
    EXPECT_EQ(::cfgetispeed(&tio), want) << baud;
    EXPECT_EQ(::cfgetospeed(&tio), want) << baud;
    EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  }
  dev.unplug();
  ::rmdir(dir.c_str());
}

TEST(SerialPort, RefusesWhatIsNotASerialPort) {
  SerialPort port;
  EXPECT_EQ(port.open("/nonexistent/tty", 921600), ENOENT);
  EXPECT_EQ(port.open("/dev/null", 921600), ENOTTY);
  EXPECT_FALSE(baud_supported(123456));
  PtyDevice dev;
  dev.plug("");
  EXPECT_EQ(port.open(dev.slave_path(), 123456), EINVAL);
  EXPECT_FALSE(port.is_open());
}

TEST(SerialPort, BytesPassUnchangedIncludingControlCharacters) {
  PtyDevice dev;
  dev.plug("");
  SerialPort port;
  ASSERT_EQ(port.open(dev.slave_path(), 921600), 0);
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(dev.write(all).bytes, 256u);
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 512> buf{};
  while (got.size() < 256) {
    const IoResult r = port.read(buf, 1000);
    ASSERT_EQ(r.status, IoStatus::kOk);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
  EXPECT_EQ(got, all);  // no CR/LF translation, no XON/XOFF, no echo
}

TEST(SerialPort, HangupIsReportedAfterTheBufferedBytes) {
  PtyDevice dev;
  dev.plug("");
  SerialPort port;
  ASSERT_EQ(port.open(dev.slave_path(), 921600), 0);
  const std::vector<std::uint8_t> bytes = {1, 2, 3};
  ASSERT_EQ(dev.write(bytes).bytes, 3u);
  std::array<std::uint8_t, 16> buf{};
  IoResult r = port.read(buf, 1000);
  ASSERT_EQ(r.status, IoStatus::kOk);
  EXPECT_EQ(r.bytes, 3u);
  dev.unplug();
  r = port.read(buf, 1000);
  EXPECT_EQ(r.status, IoStatus::kHangup);
}

TEST(SerialPty, FrameEndingInA5BeforeAPauseIsDeliveredWhenTheStreamGoesQuiet) {
  // 1 in 256 frames end in 0xA5; the decoder holds such a frame until the next byte shows
  // whether the next frame's header begins at that byte. With no next byte (the device
  // paused), the reader's read times out and the frame is released.
  PtyDevice dev;
  const std::string dir = temp_dir();
  dev.plug(dir + "/yimu", 921600);
  DeviceChannel channel;
  SerialReaderConfig cfg;
  cfg.port = dir + "/yimu";
  SerialReader reader(cfg, channel);
  reader.start();
  ASSERT_TRUE(wait_for([&] { return channel.health.connects.load() >= 1; }));
  YimuFrame f = testing::frame_for(4, 0);
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  std::size_t n = encode(f, buf);
  while (buf[n - 1] != kSync0) {
    ++f.device_time_us;
    n = encode(f, buf);
  }
  const std::int64_t t0 = monotonic_now_ns();
  ASSERT_EQ(dev.write(std::span<const std::uint8_t>(buf.data(), n)).status, IoStatus::kOk);
  DeviceSample s;
  ASSERT_TRUE(wait_for([&] { return channel.queue.try_pop(s); }, 10.0));
  // Reported, not asserted (hold_timeout_ms = 2 plus scheduling).
  std::printf("frame ending in 0xA5, then a pause: delivered %.3f ms after the write\n",
              static_cast<double>(monotonic_now_ns() - t0) * 1e-6);
  EXPECT_EQ(s.seq, f.seq);
  EXPECT_EQ(s.chip1.accel, to_device_sample(f, channel.device, 0).chip1.accel);
  reader.stop();
  dev.unplug();
  ::rmdir(dir.c_str());
}

struct DeviceRun {
  std::uint8_t id = 0;
  StreamPlan plan;
  DeviceChannel channel;
  std::unique_ptr<SerialReader> reader;
  PtyDevice pty;
  std::string link;
  std::atomic<std::uint64_t> received{0};
  std::int64_t close_ns = 0;
  std::int64_t hangup_ns = 0;
  std::uint64_t mismatches = 0;
  std::uint64_t backward_stamps = 0;
  std::vector<std::uint32_t> headed_cuts;  ///< truncated slots that kept a whole header
  std::string first_mismatch;
  bool writer_ok = true;
  std::string writer_error;
};

TEST(SerialPty, TenMinutesAt1kHzPerDeviceEveryGoodFrameDecodedEveryBadOneCounted) {
  constexpr std::uint32_t kSlots = 600'000;  // 10 min at 1 kHz
  constexpr std::uint32_t kChunk = 1000;     // 1 s of device time per write burst
  constexpr std::size_t kDevices = 3;
  const std::string dir = temp_dir();
  std::array<DeviceRun, kDevices> runs;
  for (std::size_t d = 0; d < kDevices; ++d) {
    auto& run = runs[d];
    run.id = static_cast<std::uint8_t>(d);
    run.plan = make_plan(kSlots, kSlots / 2 + kChunk * static_cast<std::uint32_t>(d), 1234 + d);
    run.channel.device = static_cast<DeviceId>(d);
    run.link = dir + "/yimu" + std::to_string(d);
    run.pty.plug(run.link, 921600);
    SerialReaderConfig cfg;
    cfg.port = run.link;
    cfg.baud = 921600;
    cfg.expected_device_id = static_cast<int>(d);
    run.reader = std::make_unique<SerialReader>(cfg, run.channel);
  }
  for (auto& run : runs) run.reader->start();

  std::atomic<bool> done{false};
  std::thread consumer([&] {
    std::array<std::size_t, kDevices> next{};
    std::array<std::int64_t, kDevices> last_stamp{};
    DeviceSample s;
    while (!done.load()) {
      bool any = false;
      for (std::size_t d = 0; d < kDevices; ++d) {
        auto& run = runs[d];
        while (run.channel.queue.try_pop(s)) {
          any = true;
          const std::size_t k = next[d]++;
          if (k >= run.plan.good.size()) {
            ++run.mismatches;
            continue;
          }
          const std::uint32_t slot = run.plan.good[k];
          const YimuFrame want = testing::frame_for(run.id, slot);
          const DeviceSample expect = to_device_sample(want, run.channel.device, s.stamp_ns);
          const bool same =
              s.seq == expect.seq && s.device == expect.device && s.has_chip2 &&
              s.chip1.accel == expect.chip1.accel && s.chip1.gyro == expect.chip1.gyro &&
              s.chip1.temperature == expect.chip1.temperature &&
              s.chip2.accel == expect.chip2.accel && s.chip2.gyro == expect.chip2.gyro &&
              s.chip2.temperature == expect.chip2.temperature;
          if (!same && run.mismatches++ == 0) {
            run.first_mismatch = "sample " + std::to_string(k) + " seq " + std::to_string(s.seq) +
                                 " expected slot " + std::to_string(slot);
          }
          if (s.stamp_ns <= last_stamp[d]) ++run.backward_stamps;
          last_stamp[d] = s.stamp_ns;
          run.received.store(k + 1);
        }
      }
      if (!any) std::this_thread::yield();
    }
  });

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> writers;
  for (auto& run_ref : runs) {
    writers.emplace_back([&run = run_ref] {
      std::mt19937_64 rng(99 + run.id);
      // The reader flushes stale input when it opens the port: start once it has.
      if (!wait_for([&] { return run.channel.health.connects.load() >= 1; })) {
        run.writer_ok = false;
        run.writer_error = "reader never opened the port";
        return;
      }
      std::vector<std::uint8_t> bytes;
      std::size_t good_through = 0;
      for (std::uint32_t begin = 0; begin < kSlots; begin += kChunk) {
        const std::uint32_t end = begin + kChunk;
        if (begin == run.plan.unplug_at) {
          run.close_ns = monotonic_now_ns();
          run.pty.unplug();
          if (!wait_for([&] { return run.channel.health.disconnects.load() >= 1; })) {
            run.writer_ok = false;
            run.writer_error = "hang-up never detected";
            return;
          }
          run.hangup_ns = run.channel.health.last_hangup_ns.load();
          run.pty.plug(run.link, 921600);
          if (!wait_for([&] { return run.channel.health.connects.load() >= 2; })) {
            run.writer_ok = false;
            run.writer_error = "reader never reopened the port";
            return;
          }
        }
        bytes.clear();
        testing::append_slots(run.plan, run.id, begin, end, rng, bytes, &run.headed_cuts);
        if (run.pty.write(bytes).status != IoStatus::kOk) {
          run.writer_ok = false;
          run.writer_error = "write to pty master failed";
          return;
        }
        while (good_through < run.plan.good.size() && run.plan.good[good_through] < end) {
          ++good_through;
        }
        // Flow control at 1 s of device time: never more than a queue's worth in flight.
        if (!wait_for([&] { return run.received.load() >= good_through; })) {
          run.writer_ok = false;
          run.writer_error = "stalled: received " + std::to_string(run.received.load()) + " of " +
                             std::to_string(good_through) + " after slot " + std::to_string(end);
          return;
        }
      }
    });
  }
  for (auto& w : writers) w.join();
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done.store(true);
  consumer.join();
  for (auto& run : runs) run.reader->stop();

  std::uint64_t total = 0;
  for (auto& run : runs) {
    SCOPED_TRACE("device " + std::to_string(run.id));
    ASSERT_TRUE(run.writer_ok) << run.writer_error;
    const DeviceHealth h = run.channel.health.snapshot(monotonic_now_ns());
    const StreamPlan& p = run.plan;
    EXPECT_EQ(run.mismatches, 0u) << run.first_mismatch;  // no corrupted frame delivered
    EXPECT_EQ(run.received.load(), p.good.size());        // every good frame, in order
    EXPECT_EQ(h.samples, p.good.size());
    EXPECT_EQ(h.queue_drops, 0u);
    EXPECT_EQ(h.lost, p.not_delivered());  // every frame not delivered is counted
    EXPECT_EQ(h.duplicates, p.duplicates);
    // Every bit-flipped frame and every truncated one that kept its header is a complete
    // candidate once the following bytes arrive, and must be rejected and counted: by its CRC,
    // or (CRC matching by chance) because the next frame's header starts inside it. Not
    // counted: a cut frame right before the unplug (its bytes go with the hang-up) or at the
    // very end (nothing follows it).
    std::uint64_t headed_cuts = 0;
    for (std::uint32_t slot : run.headed_cuts) {
      if (slot + 1 != p.unplug_at && slot + 1 != kSlots) ++headed_cuts;
    }
    EXPECT_GE(h.crc_errors + h.truncated_frames, p.bit_flips + headed_cuts);
    EXPECT_GE(h.crc_errors, p.bit_flips);
    EXPECT_EQ(h.wrong_device, 0u);
    EXPECT_EQ(h.seq_backward, 0u);
    EXPECT_EQ(h.connects, 2u);
    EXPECT_EQ(h.disconnects, 1u);
    EXPECT_EQ(run.backward_stamps, 0u);  // S19: stamps strictly increase
    const double detect_ms = static_cast<double>(run.hangup_ns - run.close_ns) * 1e-6;
    EXPECT_GE(detect_ms, 0.0);
    EXPECT_LT(detect_ms, 5000.0);  // sanity only; the figure is reported, not asserted
    std::printf(
        "device %u: %zu good of %u slots; lost %llu (flips %llu, truncated %llu, wrong baud "
        "%llu, unplugged %llu); crc_errors %llu, truncated frames rejected although their "
        "CRC matched %llu, bad_headers %llu, skipped %llu B, duplicates %llu; cut frames with "
        "a header %llu (checked: %llu); unplug detected after %.3f ms\n",
        run.id, p.good.size(), kSlots, static_cast<unsigned long long>(h.lost),
        static_cast<unsigned long long>(p.bit_flips), static_cast<unsigned long long>(p.truncated),
        static_cast<unsigned long long>(p.wrong_baud), static_cast<unsigned long long>(p.unplugged),
        static_cast<unsigned long long>(h.crc_errors),
        static_cast<unsigned long long>(h.truncated_frames),
        static_cast<unsigned long long>(h.bad_headers),
        static_cast<unsigned long long>(h.skipped_bytes),
        static_cast<unsigned long long>(h.duplicates),
        static_cast<unsigned long long>(run.headed_cuts.size()),
        static_cast<unsigned long long>(headed_cuts), detect_ms);
    ::testing::Test::RecordProperty("unplug_detect_ms_device" + std::to_string(run.id),
                                    std::to_string(detect_ms));
    total += h.samples;
  }
  std::printf("%llu samples (%u s of 1 kHz device time x %zu devices) in %.2f s wall\n",
              static_cast<unsigned long long>(total), kSlots / 1000, kDevices, elapsed_s);
  for (auto& run : runs) run.pty.unplug();
  ::rmdir(dir.c_str());
}

}  // namespace
}  // namespace hesa::imu

#include "drivers/imu/serial_reader.hpp"

#include <termios.h>
#include <time.h>

#include <array>

#include "drivers/imu/frame_sample.hpp"
#include "drivers/imu/serial_port.hpp"

namespace hesa::imu {

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {
void sleep_ms(int ms) noexcept {
  timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1'000'000L};
  ::nanosleep(&ts, nullptr);
}
}  // namespace

SerialReader::SerialReader(SerialReaderConfig config, DeviceChannel& channel)
    : config_(std::move(config)), channel_(channel) {}

SerialReader::~SerialReader() { stop(); }

void SerialReader::start() {
  stop_.store(false);
  clock_ = DeviceClock{};
  rate_ = RateMeter{};
  thread_ = std::thread([this] { run(); });
}

void SerialReader::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void SerialReader::publish_decoder_stats() noexcept {
  const DecoderStats& s = decoder_.stats();
  constexpr auto r = std::memory_order_relaxed;
  auto& h = channel_.health;
  h.crc_errors.store(s.crc_errors, r);
  h.bad_headers.store(s.bad_headers, r);
  h.skipped_bytes.store(s.skipped_bytes, r);
  h.lost.store(s.lost, r);
  h.duplicates.store(s.duplicates, r);
  h.seq_backward.store(s.seq_backward, r);
  h.truncated_frames.store(s.truncated, r);
}

void SerialReader::deliver(const YimuFrame& frame, std::int64_t now_ns) noexcept {
  auto& h = channel_.health;
  constexpr auto r = std::memory_order_relaxed;
  if (config_.expected_device_id >= 0 && frame.device_id != config_.expected_device_id) {
    h.wrong_device.fetch_add(1, r);
    return;
  }
  const std::int64_t stamp = clock_.to_host_ns(frame.device_time_us, now_ns);
  const DeviceSample sample = to_device_sample(frame, channel_.device, stamp);
  if (channel_.queue.try_push(sample)) {
    h.samples.fetch_add(1, r);
  } else {
    h.queue_drops.fetch_add(1, r);
  }
  h.last_sample_ns.store(stamp, r);
  if (rate_.add(now_ns)) h.rate_hz.store(rate_.rate_hz(), r);
}

void SerialReader::run() noexcept {
  SerialPort port;
  std::array<std::uint8_t, 4096> buf{};
  auto& h = channel_.health;
  constexpr auto r = std::memory_order_relaxed;
  while (!stop_.load(r)) {
    if (!port.is_open()) {
      const int e = port.open(config_.port, config_.baud);
      if (e != 0) {
        h.last_errno.store(e, r);
        sleep_ms(config_.reconnect_interval_ms);
        continue;
      }
      if (config_.flush_on_open) ::tcflush(port.fd(), TCIFLUSH);
      h.connects.fetch_add(1, r);
      h.connected.store(true, r);
    }
    const IoResult res =
        port.read(buf, decoder_.holding() ? config_.hold_timeout_ms : config_.poll_timeout_ms);
    const std::int64_t now = monotonic_now_ns();
    YimuFrame frame;
    if (res.status != IoStatus::kOk) {
      // No byte came: a frame held for its look-ahead is decided on what is there.
      while (decoder_.release_held(frame)) deliver(frame, now);
    }
    if (res.status == IoStatus::kHangup || res.status == IoStatus::kError) {
      if (res.status == IoStatus::kHangup) h.last_hangup_ns.store(now, r);
      if (res.status == IoStatus::kError) h.read_errors.fetch_add(1, r);
      h.last_errno.store(res.error_number, r);
      port.close();
      h.connected.store(false, r);
      h.disconnects.fetch_add(1, r);
      decoder_.reset_stream();
      publish_decoder_stats();
      continue;
    }
    if (res.status == IoStatus::kTimeout) {
      if (rate_.roll(now)) h.rate_hz.store(rate_.rate_hz(), r);
      publish_decoder_stats();
      continue;
    }
    std::size_t at = 0;
    while (at < res.bytes) {
      at += decoder_.feed(std::span<const std::uint8_t>(buf.data() + at, res.bytes - at));
      while (decoder_.next(frame)) deliver(frame, now);
    }
    publish_decoder_stats();
  }
  h.connected.store(false, r);
}

}  // namespace hesa::imu

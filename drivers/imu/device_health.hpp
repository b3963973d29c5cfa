// Per-device health, written by the device's reader thread and read by anyone (status,
// supervisor glue) without locks: every counter is a relaxed atomic, so a snapshot is not one
// instant, but every number in it is one the reader really wrote.
#pragma once

#include <atomic>
#include <cstdint>

#include "common/imu_sample.hpp"
#include "common/spsc_queue.hpp"

namespace hesa::imu {

/// 1 s of samples at 1 kHz: a control thread that stalls longer than that loses samples
/// (counted in queue_drops) rather than stalling the reader.
inline constexpr std::size_t kSampleQueueCapacity = 1024;
using SampleQueue = SpscQueue<DeviceSample, kSampleQueueCapacity>;

/// A consistent-enough copy of a device's counters.
struct DeviceHealth {
  bool connected = false;
  double rate_hz = 0.0;                ///< samples per second over the last full 1 s window
  std::uint64_t samples = 0;           ///< samples pushed to the queue
  std::uint64_t queue_drops = 0;       ///< samples refused by a full queue
  std::uint64_t crc_errors = 0;        ///< serial: frames rejected for their CRC
  std::uint64_t bad_headers = 0;       ///< serial: impossible headers after a sync pattern
  std::uint64_t truncated_frames = 0;  ///< serial: cut-short frames completed by the next one
  std::uint64_t skipped_bytes = 0;     ///< serial: bytes outside accepted frames
  std::uint64_t lost = 0;              ///< sequence gaps (serial) / missed periods (i2c)
  std::uint64_t duplicates = 0;        ///< serial: repeated sequence numbers, dropped
  std::uint64_t seq_backward = 0;      ///< serial: device restarts seen in the sequence
  std::uint64_t wrong_device = 0;      ///< serial: frames from another device id, dropped
  std::uint64_t read_errors = 0;  ///< i2c: failed transfers (each retry counts); serial: I/O errors
  std::uint64_t connects = 0;     ///< successful opens / initialisations
  std::uint64_t disconnects = 0;  ///< hang-ups (serial) / chip lost (i2c)
  int last_errno = 0;             ///< errno of the last failed open/read, 0 if none
  std::int64_t last_sample_ns = 0;       ///< stamp of the newest sample, 0 before the first
  std::int64_t last_hangup_ns = 0;       ///< host time the last hang-up was detected, 0 if none
  std::int64_t last_sample_age_ns = -1;  ///< now - last_sample_ns at the snapshot, -1 if none
};

class HealthCounters {
 public:
  std::atomic<bool> connected{false};
  std::atomic<double> rate_hz{0.0};
  std::atomic<std::uint64_t> samples{0}, queue_drops{0}, crc_errors{0}, bad_headers{0},
      truncated_frames{0}, skipped_bytes{0}, lost{0}, duplicates{0}, seq_backward{0},
      wrong_device{0}, read_errors{0}, connects{0}, disconnects{0};
  std::atomic<int> last_errno{0};
  std::atomic<std::int64_t> last_sample_ns{0}, last_hangup_ns{0};

  DeviceHealth snapshot(std::int64_t now_ns) const noexcept {
    DeviceHealth h;
    constexpr auto r = std::memory_order_relaxed;
    h.connected = connected.load(r);
    h.rate_hz = rate_hz.load(r);
    h.samples = samples.load(r);
    h.queue_drops = queue_drops.load(r);
    h.crc_errors = crc_errors.load(r);
    h.bad_headers = bad_headers.load(r);
    h.truncated_frames = truncated_frames.load(r);
    h.skipped_bytes = skipped_bytes.load(r);
    h.lost = lost.load(r);
    h.duplicates = duplicates.load(r);
    h.seq_backward = seq_backward.load(r);
    h.wrong_device = wrong_device.load(r);
    h.read_errors = read_errors.load(r);
    h.connects = connects.load(r);
    h.disconnects = disconnects.load(r);
    h.last_errno = last_errno.load(r);
    h.last_sample_ns = last_sample_ns.load(r);
    h.last_hangup_ns = last_hangup_ns.load(r);
    h.last_sample_age_ns = h.last_sample_ns == 0 ? -1 : now_ns - h.last_sample_ns;
    return h;
  }
};

/// Samples per second over consecutive 1 s windows of host time (reader thread only).
class RateMeter {
 public:
  /// Returns true when a window closed and `rate_hz()` changed.
  bool add(std::int64_t now_ns) noexcept {
    if (window_start_ns_ == 0) window_start_ns_ = now_ns;
    ++count_;
    return roll(now_ns);
  }
  /// Closes windows with no samples too (call on timeouts).
  bool roll(std::int64_t now_ns) noexcept {
    if (window_start_ns_ == 0) return false;
    const std::int64_t elapsed = now_ns - window_start_ns_;
    if (elapsed < 1'000'000'000) return false;
    rate_hz_ = static_cast<double>(count_) * 1e9 / static_cast<double>(elapsed);
    count_ = 0;
    window_start_ns_ = now_ns;
    return true;
  }
  double rate_hz() const noexcept { return rate_hz_; }

 private:
  std::int64_t window_start_ns_ = 0;
  std::uint64_t count_ = 0;
  double rate_hz_ = 0.0;
};

/// What a reader thread fills and a control thread drains.
struct DeviceChannel {
  DeviceId device = DeviceId::kTorso;
  SampleQueue queue;
  HealthCounters health;
};

/// The host monotonic clock (CLOCK_MONOTONIC), ns.
std::int64_t monotonic_now_ns() noexcept;

}  // namespace hesa::imu

// Resynchronising stream decoder for the yIMU protocol v1 (docs/yimu-protocol.md). Pure: bytes
// in, frames out, no I/O. It never accepts a frame whose CRC does not match; after a bad
// header or a bad CRC it drops one byte and rescans what it has buffered, so a good frame that
// starts inside a truncated or corrupted one is still found.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/imu/sequence_tracker.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {

struct DecoderStats {
  std::uint64_t frames = 0;         ///< frames accepted and returned (duplicates excluded)
  std::uint64_t crc_errors = 0;     ///< complete candidate frames whose CRC did not match
  std::uint64_t bad_headers = 0;    ///< sync seen but length/version/id/flags impossible
  std::uint64_t skipped_bytes = 0;  ///< bytes discarded outside any accepted frame
  std::uint64_t lost = 0;           ///< frames missing according to the sequence numbers
  std::uint64_t duplicates = 0;     ///< frames with the previous frame's sequence (dropped)
  std::uint64_t seq_backward = 0;   ///< backward sequence jumps (device restart)
  std::uint64_t stream_resets = 0;  ///< reset_stream() calls (reconnects)
};

class YimuDecoder {
 public:
  static constexpr std::size_t kBufferBytes = 512;

  /// Copies as many bytes as fit into the internal buffer; returns how many were taken
  /// (at least min(bytes.size(), kBufferBytes - kMaxFrameBytes) after next() returned false).
  /// rt-safe.
  std::size_t feed(std::span<const std::uint8_t> bytes) noexcept;

  /// The next accepted frame from the buffered bytes; false when more bytes are needed.
  /// rt-safe.
  bool next(YimuFrame& out) noexcept;

  /// Forgets buffered partial bytes (after a hang-up) but keeps the sequence accounting, so
  /// frames lost while unplugged are counted. rt-safe.
  void reset_stream() noexcept;

  const DecoderStats& stats() const noexcept { return stats_; }
  std::size_t buffered() const noexcept { return end_ - start_; }

 private:
  void drop(std::size_t n) noexcept;

  std::array<std::uint8_t, kBufferBytes> buf_{};
  std::size_t start_ = 0;
  std::size_t end_ = 0;
  DecoderStats stats_;
  std::array<SequenceTracker, 256> sequences_{};
};

}  // namespace hesa::imu

// Resynchronising stream decoder for the yIMU protocol v1 (docs/yimu-protocol.md). Pure: bytes
// in, frames out, no I/O. It never accepts a frame whose CRC does not match; after a bad
// header or a bad CRC it drops one byte and rescans what it has buffered, so a good frame that
// starts inside a truncated or corrupted one is still found. A CRC-valid candidate inside which
// (or at whose last byte) another frame's header begins is a truncated frame completed by the
// next frame's bytes: it is rejected (counted in `truncated`) and decoding resumes at that
// header. Deciding this can need up to kLookaheadBytes past the candidate, so a frame whose
// tail could start a header (1 in 256: its last byte is 0xA5) is held until the next byte
// arrives, or until release_held() says the stream went quiet.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/imu/sequence_tracker.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace hesa::imu {

struct DecoderStats {
  std::uint64_t frames = 0;       ///< frames accepted and returned (duplicates excluded)
  std::uint64_t crc_errors = 0;   ///< complete candidate frames whose CRC did not match
  std::uint64_t bad_headers = 0;  ///< sync seen but length/version/id/flags impossible
  /// CRC-valid candidates rejected because a valid frame header starts inside them or at their
  /// last byte: a frame cut short whose missing tail was filled by the next frame's bytes.
  std::uint64_t truncated = 0;
  std::uint64_t skipped_bytes = 0;  ///< bytes discarded outside any accepted frame
  std::uint64_t lost = 0;           ///< frames missing according to the sequence numbers
  std::uint64_t duplicates = 0;     ///< frames with the previous frame's sequence (dropped)
  std::uint64_t seq_backward = 0;   ///< backward sequence jumps (device restart)
  std::uint64_t stream_resets = 0;  ///< reset_stream() calls (reconnects)
};

class YimuDecoder {
 public:
  static constexpr std::size_t kBufferBytes = 512;
  /// Bytes past a CRC-valid candidate that may be needed to tell whether a frame header
  /// starts at its last byte (that byte plus the 5 following ones form the header).
  static constexpr std::size_t kLookaheadBytes = kHeaderBytes - 1;
  /// What can stay buffered after next() returned false: one incomplete candidate, or one
  /// complete candidate held for its look-ahead (at most kLookaheadBytes - 1 of them present).
  static constexpr std::size_t kMaxPendingBytes = kMaxFrameBytes + kLookaheadBytes - 1;

  /// Copies as many bytes as fit into the internal buffer; returns how many were taken
  /// (at least min(bytes.size(), kBufferBytes - kMaxPendingBytes) after next() returned
  /// false). rt-safe.
  std::size_t feed(std::span<const std::uint8_t> bytes) noexcept;

  /// The next accepted frame from the buffered bytes; false when more bytes are needed
  /// (holding() then says whether a complete CRC-valid frame waits for look-ahead bytes).
  /// rt-safe.
  bool next(YimuFrame& out) noexcept;

  /// True when the last next() returned false while a CRC-valid frame was held for its
  /// look-ahead bytes. rt-safe.
  bool holding() const noexcept { return holding_; }

  /// The stream has gone quiet (a read timed out): decides a held frame on the bytes present
  /// (a header that is not complete counts as no header) and returns it if it is accepted.
  /// Call it until it returns false; without a held frame it returns false at once. rt-safe.
  bool release_held(YimuFrame& out) noexcept;

  /// Forgets buffered partial bytes (after a hang-up) but keeps the sequence accounting, so
  /// frames lost while unplugged are counted. rt-safe.
  void reset_stream() noexcept;

  const DecoderStats& stats() const noexcept { return stats_; }
  std::size_t buffered() const noexcept { return end_ - start_; }

 private:
  void drop(std::size_t n) noexcept;
  bool accept(const std::uint8_t* p, std::size_t total, YimuFrame& out) noexcept;

  std::array<std::uint8_t, kBufferBytes> buf_{};
  std::size_t start_ = 0;
  std::size_t end_ = 0;
  bool holding_ = false;
  bool idle_ = false;  ///< set only inside release_held()
  DecoderStats stats_;
  std::array<SequenceTracker, 256> sequences_{};
};

}  // namespace hesa::imu

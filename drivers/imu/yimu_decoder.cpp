#include "drivers/imu/yimu_decoder.hpp"

#include <cstring>

namespace hesa::imu {

std::size_t YimuDecoder::feed(std::span<const std::uint8_t> bytes) noexcept {
  if (start_ == end_) start_ = end_ = 0;
  if (end_ + bytes.size() > kBufferBytes && start_ > 0) {
    std::memmove(buf_.data(), buf_.data() + start_, end_ - start_);
    end_ -= start_;
    start_ = 0;
  }
  const std::size_t room = kBufferBytes - end_;
  const std::size_t n = bytes.size() < room ? bytes.size() : room;
  if (n > 0) std::memcpy(buf_.data() + end_, bytes.data(), n);
  end_ += n;
  return n;
}

void YimuDecoder::drop(std::size_t n) noexcept {
  stats_.skipped_bytes += n;
  start_ += n;
}

void YimuDecoder::reset_stream() noexcept {
  stats_.skipped_bytes += end_ - start_;
  start_ = end_ = 0;
  holding_ = false;
  ++stats_.stream_resets;
}

namespace {

enum class HeaderAt : std::uint8_t { kNo, kYes, kNeedMore };

/// Whether the bytes at h (h[0] == kSync0, n of them present) begin a valid frame header,
/// deciding as early as the present bytes allow.
HeaderAt header_at(const std::uint8_t* h, std::size_t n) noexcept {
  if (n < 2) return HeaderAt::kNeedMore;
  if (h[1] != kSync1) return HeaderAt::kNo;
  if (n < 3) return HeaderAt::kNeedMore;
  if (h[2] != body_length(false) && h[2] != body_length(true)) return HeaderAt::kNo;
  if (n < 4) return HeaderAt::kNeedMore;
  if (h[3] != kProtocolVersion) return HeaderAt::kNo;
  if (n < 5) return HeaderAt::kNeedMore;
  if (h[4] == kReservedDeviceId) return HeaderAt::kNo;
  if (n < kHeaderBytes) return HeaderAt::kNeedMore;
  return header_valid(h[2], h[3], h[4], h[5]) ? HeaderAt::kYes : HeaderAt::kNo;
}

constexpr std::size_t kNoHeader = 0;
constexpr std::size_t kNeedMore = static_cast<std::size_t>(-1);

/// The offset of the first valid frame header that starts inside the candidate p[0, total)
/// after its own sync byte, kNoHeader if there is none, kNeedMore if a header that starts
/// there cannot be decided on the `avail` bytes present.
std::size_t inner_header(const std::uint8_t* p, std::size_t total, std::size_t avail) noexcept {
  const std::uint8_t* q = p + 1;
  const std::uint8_t* const end = p + total;
  while (q < end) {
    const void* hit = std::memchr(q, kSync0, static_cast<std::size_t>(end - q));
    if (hit == nullptr) return kNoHeader;
    q = static_cast<const std::uint8_t*>(hit);
    const auto at = static_cast<std::size_t>(q - p);
    switch (header_at(q, avail - at)) {
      case HeaderAt::kYes:
        return at;
      case HeaderAt::kNeedMore:
        return kNeedMore;
      case HeaderAt::kNo:
        break;
    }
    ++q;
  }
  return kNoHeader;
}

}  // namespace

bool YimuDecoder::release_held(YimuFrame& out) noexcept {
  if (!holding_) return false;
  idle_ = true;
  const bool got = next(out);
  idle_ = false;
  return got;
}

bool YimuDecoder::accept(const std::uint8_t* p, std::size_t total, YimuFrame& out) noexcept {
  YimuFrame frame;
  frame.device_id = p[4];
  frame.flags = p[5];
  frame.seq = static_cast<std::uint16_t>(p[6] | (p[7] << 8));
  frame.device_time_us =
      static_cast<std::uint32_t>(p[8]) | (static_cast<std::uint32_t>(p[9]) << 8) |
      (static_cast<std::uint32_t>(p[10]) << 16) | (static_cast<std::uint32_t>(p[11]) << 24);
  frame.chip1 = unpack_chip(p + 12);
  if (frame.has_chip2()) frame.chip2 = unpack_chip(p + 12 + kChipBytes);
  start_ += total;
  const SeqUpdate seq = sequences_[frame.device_id].update(frame.seq);
  switch (seq.verdict) {
    case SeqVerdict::kDuplicate:
      ++stats_.duplicates;
      return false;
    case SeqVerdict::kGap:
      stats_.lost += seq.lost;
      break;
    case SeqVerdict::kBackward:
      ++stats_.seq_backward;
      break;
    case SeqVerdict::kFirst:
    case SeqVerdict::kNext:
      break;
  }
  ++stats_.frames;
  out = frame;
  return true;
}

bool YimuDecoder::next(YimuFrame& out) noexcept {
  holding_ = false;
  while (start_ < end_) {
    const std::uint8_t* p = buf_.data() + start_;
    const std::size_t avail = end_ - start_;
    if (p[0] != kSync0) {
      const void* hit = std::memchr(p, kSync0, avail);
      drop(hit == nullptr ? avail
                          : static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - p));
      continue;
    }
    if (avail < 2) return false;
    if (p[1] != kSync1) {
      drop(1);
      continue;
    }
    if (avail < kHeaderBytes) return false;
    const std::uint8_t length = p[2];
    if (!header_valid(length, p[3], p[4], p[5])) {
      ++stats_.bad_headers;
      drop(1);
      continue;
    }
    const std::size_t total = kSyncBytes + 1 + length + kCrcBytes;
    if (avail < total) return false;
    const std::size_t crc_at = kLengthOffset + 1 + length;
    const std::uint16_t computed =
        crc16_ccitt(std::span<const std::uint8_t>(p + kLengthOffset, 1 + std::size_t{length}));
    const auto received = static_cast<std::uint16_t>((p[crc_at] << 8) | p[crc_at + 1]);
    if (computed != received) {
      ++stats_.crc_errors;
      drop(1);
      continue;
    }
    // The CRC matches. A frame cut short and completed by the next frame's first bytes can
    // match too (1 in 256 when only the CRC's low byte is missing and the next sync 0xA5
    // stands in for it): then the next frame's header begins inside the candidate or at its
    // last byte. A genuine frame is followed by the next sync (0xA5 0x5A) or by nothing.
    const std::size_t inner = inner_header(p, total, avail);
    if (inner == kNeedMore && !idle_) {
      holding_ = true;
      return false;
    }
    if (inner != kNoHeader && inner != kNeedMore) {
      ++stats_.truncated;
      drop(inner);
      continue;
    }
    if (accept(p, total, out)) return true;
  }
  return false;
}

}  // namespace hesa::imu

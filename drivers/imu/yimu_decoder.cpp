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
  ++stats_.stream_resets;
}

bool YimuDecoder::next(YimuFrame& out) noexcept {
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
        continue;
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
  return false;
}

}  // namespace hesa::imu

// Per-device sequence-number accounting (SAFETY.md S20): lost, duplicated and backward frames.
// Pure, rt-safe.
#pragma once

#include <cstdint>

namespace hesa::imu {

enum class SeqVerdict : std::uint8_t {
  kFirst,      ///< first frame seen
  kNext,       ///< exactly the successor
  kGap,        ///< forward jump: `lost` frames missing
  kDuplicate,  ///< same sequence number as the previous frame (drop it)
  kBackward,   ///< a backward jump (device restart or reorder): accepted, tracking restarts
};

struct SeqUpdate {
  SeqVerdict verdict = SeqVerdict::kFirst;
  std::uint32_t lost = 0;  ///< frames missing before this one (kGap only)
};

class SequenceTracker {
 public:
  /// rt-safe. A forward distance below 32768 is a gap; 0 is a duplicate; the rest is backward.
  SeqUpdate update(std::uint16_t seq) noexcept {
    SeqUpdate u;
    if (!seen_) {
      seen_ = true;
      last_ = seq;
      return u;
    }
    const auto distance = static_cast<std::uint16_t>(seq - last_);
    if (distance == 0) {
      u.verdict = SeqVerdict::kDuplicate;
      return u;
    }
    last_ = seq;
    if (distance == 1) {
      u.verdict = SeqVerdict::kNext;
    } else if (distance < 0x8000u) {
      u.verdict = SeqVerdict::kGap;
      u.lost = distance - 1u;
    } else {
      u.verdict = SeqVerdict::kBackward;
    }
    return u;
  }
  void reset() noexcept { seen_ = false; }
  bool seen() const noexcept { return seen_; }
  std::uint16_t last() const noexcept { return last_; }

 private:
  bool seen_ = false;
  std::uint16_t last_ = 0;
};

}  // namespace hesa::imu

// Sliding one-second sums over ticks without a growing buffer (S11 overrun share, S22
// saturation share, S29 rejected frames). The second is cut into kBuckets buckets of whole
// ticks; the sum covers the current (partial) bucket plus the kBuckets previous full ones, so
// it always spans at least 1 s once that much time has passed, and at most 1 s + one bucket.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace hesa::safety {

struct WindowCounterState {
  static constexpr int kBuckets = 20;
  std::array<std::uint64_t, kBuckets + 1> numerator{};
  std::array<std::uint64_t, kBuckets + 1> denominator{};
  int current = 0;  ///< bucket being filled
  std::int64_t ticks_in_bucket = 0;
  std::int64_t ticks_seen = 0;  ///< saturates at the window length
};

class WindowCounter {
 public:
  /// ticks_per_bucket = ceil(window_s / kBuckets / period_s), at least 1.
  WindowCounter() = default;
  WindowCounter(double period_s, double window_s) noexcept {
    const double per = window_s / WindowCounterState::kBuckets / period_s;
    ticks_per_bucket_ =
        (std::isfinite(per) && per > 1.0) ? static_cast<std::int64_t>(std::ceil(per)) : 1;
    window_ticks_ = ticks_per_bucket_ * WindowCounterState::kBuckets;
  }

  /// Adds this tick's counts. rt-safe.
  void add(std::uint64_t numerator, std::uint64_t denominator,
           WindowCounterState& s) const noexcept {
    if (s.ticks_in_bucket >= ticks_per_bucket_) {
      s.current = (s.current + 1) % (WindowCounterState::kBuckets + 1);
      s.numerator[static_cast<std::size_t>(s.current)] = 0;
      s.denominator[static_cast<std::size_t>(s.current)] = 0;
      s.ticks_in_bucket = 0;
    }
    s.numerator[static_cast<std::size_t>(s.current)] += numerator;
    s.denominator[static_cast<std::size_t>(s.current)] += denominator;
    ++s.ticks_in_bucket;
    if (s.ticks_seen < window_ticks_) ++s.ticks_seen;
  }

  static std::uint64_t numerator_sum(const WindowCounterState& s) noexcept {
    std::uint64_t sum = 0;
    for (auto v : s.numerator) sum += v;
    return sum;
  }
  static std::uint64_t denominator_sum(const WindowCounterState& s) noexcept {
    std::uint64_t sum = 0;
    for (auto v : s.denominator) sum += v;
    return sum;
  }
  /// True once the window has seen a full second of ticks.
  bool full(const WindowCounterState& s) const noexcept { return s.ticks_seen >= window_ticks_; }
  std::int64_t ticks_per_bucket() const noexcept { return ticks_per_bucket_; }

 private:
  std::int64_t ticks_per_bucket_ = 1;
  std::int64_t window_ticks_ = WindowCounterState::kBuckets;
};

}  // namespace hesa::safety

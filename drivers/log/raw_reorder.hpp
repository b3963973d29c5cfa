// Puts the samples of a live run into raw-log v1 order (non-decreasing t_ns) before they are
// written. A tick's batches are not in stamp order across devices: a sample stamped just before
// a tick's drain can land in the next tick, after a later-stamped sample of another device. So
// samples wait, in stamp order, until they are `hold_ns()` older than the newest tick; every
// sample that old has normally been drained by then.
//
// Under overload (a stalled reader or control thread) a sample can still arrive later than the
// hold, behind rows already written. It cannot be written in order, and the log is worth more
// than that one sample: it is left out and counted (never silently), and the hold is raised to
// twice that sample's age on arrival (up to kMaxHoldNs) so that the next stall of that size
// loses nothing. The default hold, 100 ms, is far above a tick and holds ~150 samples.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/imu_sample.hpp"

namespace hesa::log {

class RawReorderBuffer {
 public:
  static constexpr std::int64_t kMaxHoldNs = 1'000'000'000;

  explicit RawReorderBuffer(std::int64_t hold_ns = 100'000'000) : hold_ns_(hold_ns) {}

  /// Adds one tick's samples (any order across devices; each device's own in its order).
  /// `newest_ns`: the tick's stamp (a sample's age on arrival is measured against it).
  template <typename Range>
  void add_tick(const Range& samples, std::int64_t newest_ns) {
    newest_ns_ = std::max(newest_ns_, newest_ns);
    const auto held = static_cast<std::ptrdiff_t>(pending_.size());
    for (const DeviceSample& s : samples) pending_.push_back(s);
    // pending_ is in stamp order: sort only the new samples and merge them in, the same order as
    // a stable sort of the whole (a device's own samples keep their order).
    const auto by_stamp = [](const DeviceSample& a, const DeviceSample& b) {
      return a.stamp_ns < b.stamp_ns;
    };
    std::stable_sort(pending_.begin() + held, pending_.end(), by_stamp);
    std::inplace_merge(pending_.begin(), pending_.begin() + held, pending_.end(), by_stamp);
  }

  /// Hands the samples older than `newest − hold_ns()` (newest: the latest tick stamp given to
  /// add_tick) to `write` in stamp order; `late(s, lateness_ns)` gets each one that is behind a
  /// sample already written, by lateness_ns (it is not written). A late sample raises the hold
  /// at once, for the rest of this release too.
  template <typename Write, typename Late>
  void release(Write&& write, Late&& late) {
    release_before(false, write, late);
  }
  /// End of the run: everything still held.
  template <typename Write, typename Late>
  void release_all(Write&& write, Late&& late) {
    release_before(true, write, late);
  }

  std::int64_t hold_ns() const noexcept { return hold_ns_; }
  std::uint64_t late_samples() const noexcept { return late_samples_; }
  std::int64_t late_max_ns() const noexcept { return late_max_ns_; }
  std::size_t held() const noexcept { return pending_.size(); }

 private:
  template <typename Write, typename Late>
  void release_before(bool all, Write& write, Late& late) {
    std::size_t n = 0;
    while (n < pending_.size() && (all || pending_[n].stamp_ns < newest_ns_ - hold_ns_)) {
      const DeviceSample& s = pending_[n++];
      if (s.stamp_ns < last_written_ns_) {
        const std::int64_t lateness_ns = last_written_ns_ - s.stamp_ns;
        const std::int64_t age_ns = std::max(lateness_ns, newest_ns_ - s.stamp_ns);
        ++late_samples_;
        late_max_ns_ = std::max(late_max_ns_, lateness_ns);
        hold_ns_ = std::min(kMaxHoldNs, std::max(hold_ns_, 2 * age_ns));
        late(s, lateness_ns);
        continue;
      }
      write(s);
      last_written_ns_ = s.stamp_ns;
    }
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
  }

  std::vector<DeviceSample> pending_;
  std::int64_t hold_ns_;
  std::int64_t newest_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_written_ns_ = std::numeric_limits<std::int64_t>::min();
  std::uint64_t late_samples_ = 0;
  std::int64_t late_max_ns_ = 0;
};

}  // namespace hesa::log

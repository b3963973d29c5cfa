// The scripted operator of `hesa sim` and `hesa replay --assist`: presses "assist" once the
// controller is in standby, and, like a person whose request was refused (a pre-assist check
// not passed yet, S25), releases and presses again once a second until assistance starts. It
// never presses reset: a fault stays latched (S14).
#pragma once

#include <cstdint>

#include "common/mode.hpp"

namespace hesa {

class AssistOperator {
 public:
  explicit AssistOperator(std::int64_t ticks_per_s) noexcept : period_(ticks_per_s) {}
  /// The assist button for the next tick, from the mode of the last one.
  bool step(Mode last_mode) noexcept {
    seen_standby_ = seen_standby_ || last_mode == Mode::kStandby;
    ++tick_;
    if (!seen_standby_) return false;
    if (last_mode == Mode::kStandby && tick_ % period_ == 0) return false;  // release, re-press
    return true;
  }

 private:
  std::int64_t period_;
  std::int64_t tick_ = 0;
  bool seen_standby_ = false;
};

}  // namespace hesa

#include "apps/support/fault_report.hpp"

#include <bit>

namespace hesa {

void FaultReport::add(const TickOutput& out, const log::EventInputs* inputs) {
  if (!started_) {
    started_ = true;
    run_start_ns_ = out.stamp_ns;
  }
  for (std::uint8_t i = 0; i < out.event_count && i < kMaxEventsPerTick; ++i) {
    const Event& e = out.events[i];
    if (e.kind != EventKind::kFault || e.code == 0 || std::popcount(e.code) != 1) continue;
    const auto bit = static_cast<std::size_t>(std::countr_zero(e.code));
    if (bit >= kFaultBitCount) continue;
    bool seen = false;
    for (std::size_t k = 0; k < count_; ++k) seen = seen || order_[k] == bit;
    if (seen) continue;  // a fault latched again after a reset: the first one is reported
    first_[bit] = e;
    if (inputs != nullptr) rows_[bit] = inputs->row(e);
    order_[count_++] = bit;
  }
}

std::string FaultReport::lines() const {
  std::string s;
  for (std::size_t k = 0; k < count_; ++k) {
    const std::size_t bit = order_[k];
    s += "  " + log::describe_event(first_[bit], run_start_ns_);
    const Event& e = first_[bit];
    if (!rows_[bit].empty()) {
      if (e.sample == kNoSample && e.device >= 0) {
        s += "; the last " + std::string(kDeviceNames[static_cast<std::size_t>(e.device)]) +
             " row before it: " + rows_[bit];
      } else {
        s += "; input " + rows_[bit];
      }
    }
    s += '\n';
  }
  return s;
}

}  // namespace hesa

// The faults of a run for its summary: the first event of each fault that latched, said with
// the device or side, the time since the run's first tick, the value and the limit, and for a
// replayed log the FILE:LINE of the row that caused it (`hesa replay`, `hesa sim`, `hesa run`).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/tick.hpp"
#include "drivers/log/event_log.hpp"

namespace hesa {

class FaultReport {
 public:
  /// Every tick, in order. Copies fixed fields only; asks `inputs` (may be null) for the row
  /// once per fault, when it first latches.
  void add(const TickOutput& out, const log::EventInputs* inputs = nullptr);
  /// One line per fault, in latching order: "  sample_loss: thigh_right at 4.656 s of the run
  /// (tick 2328): … ; input raw.csv:2001". "" when no fault latched.
  std::string lines() const;
  std::int64_t run_start_ns() const noexcept { return run_start_ns_; }

 private:
  bool started_ = false;
  std::int64_t run_start_ns_ = 0;
  std::array<Event, kFaultBitCount> first_{};
  std::array<std::string, kFaultBitCount> rows_;
  std::array<std::size_t, kFaultBitCount> order_{};
  std::size_t count_ = 0;
};

}  // namespace hesa

// The supervisor's per-step scratch, shared by its translation units (supervisor.cpp: the
// step, the mode machine and the torque shaping; supervisor_checks.cpp: the checks). Not part
// of the supervisor's interface.
#pragma once

#include <array>
#include <cstdint>

#include "safety/supervisor.hpp"

namespace hesa::safety {

struct Supervisor::Tick {
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  SupervisorOutput* out = nullptr;
  FaultSet* latched = nullptr;  ///< the supervisor's fault latch
  Mode mode_at_start = Mode::kBoot;
  FaultSet conditions;  ///< fault conditions present this tick
  LimitSet global;      ///< limits that belong to no side

  // What the checks found, for the pre-assist checks (S25) and the mode machine.
  bool imus_fresh = true;
  bool imus_consistent = true;
  bool drives_fresh = true;
  bool drives_enabled = true;
  bool drives_no_fault = true;
  bool any_drive = false;
  bool trunk_ok = false;
  bool angles_ok = true;
  bool sign_ok = true;
  PreAssistFailures failures;
  bool reset_edge = false;  ///< the operator's request edges of this tick
  bool calibrate_edge = false;
  bool assist_edge = false;

  // The torque each side hands to the limiter and how it is shaped (S5, S18, S26).
  std::array<double, kSideCount> asked_nm{};
  std::array<LimiterSettings, kSideCount> settings{};
  std::array<LimitSet, kSideCount> extra{};  ///< limits set by the gate, not the limiter
  std::array<std::array<double, 2>, kSideCount> not_walking{};  ///< value, threshold (S31)

  void emit(EventKind kind, std::uint64_t code, int side, int device, double value,
            double threshold) noexcept {
    if (out->event_count >= kMaxSupervisorEvents) return;  // bounded by construction
    Event& e = out->events[out->event_count++];
    e = Event{};
    e.tick = tick;
    e.stamp_ns = stamp_ns;
    e.kind = kind;
    e.code = code;
    e.side = static_cast<std::int8_t>(side);
    e.device = static_cast<std::int8_t>(device);
    e.value = value;
    e.threshold = threshold;
  }

  /// Raises a fault condition; latches it (and logs it, S31) unless it is already latched.
  void raise(Fault f, int side, int device, double value, double threshold,
             bool latch = true) noexcept {
    raise(f, side, device, value, threshold, EventCause::kNone, kNoSample, latch);
  }
  /// The same, naming the cause and the sample of the device's batch that caused it.
  void raise(Fault f, int side, int device, double value, double threshold, EventCause cause,
             std::uint8_t sample, bool latch = true) noexcept {
    conditions.set(f);
    if (latch && !latched->test(f)) {
      latched->set(f);
      const std::uint8_t before = out->event_count;
      emit(EventKind::kFault, static_cast<std::uint64_t>(f), side, device, value, threshold);
      if (out->event_count == before) return;
      Event& e = out->events[before];
      e.cause = cause;
      e.sample = sample;
    }
  }
};

}  // namespace hesa::safety

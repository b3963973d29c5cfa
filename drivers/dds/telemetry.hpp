// Telemetry over Fast DDS: the controller's state per tick (best-effort, keep-last) and fault
// events (reliable, keep-all), published from the telemetry thread only (S17: the control thread
// hands snapshots over through an SPSC queue and never calls into DDS).
#pragma once

#include <cstdint>
#include <memory>

#include "common/tick.hpp"
#include "drivers/dds/participant.hpp"

namespace hesa::msg {
class ExoState;
class FaultEvent;
}  // namespace hesa::msg

namespace hesa::dds {

struct LoopStatsValues {
  std::uint64_t overruns = 0;
  double wake_latency_median_us = 0.0;
  double wake_latency_max_us = 0.0;
  double step_time_max_us = 0.0;
  std::uint64_t telemetry_dropped = 0;
};

/// Fills a state message from a tick snapshot (angles to degrees, names of mode and faults).
void to_message(const TickOutput& tick, const LoopStatsValues& loop, msg::ExoState& out);
void to_message(const Event& event, msg::FaultEvent& out);

class TelemetryPublisher {
 public:
  explicit TelemetryPublisher(const ParticipantConfig& config);
  ~TelemetryPublisher();
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  /// Telemetry thread only. Returns false when Fast DDS refused the write.
  bool publish(const TickOutput& tick, const LoopStatsValues& loop);
  bool publish(const Event& event);
  /// Number of state readers matched so far (discovery).
  int matched_state_readers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class TelemetrySubscriber {
 public:
  explicit TelemetrySubscriber(const ParticipantConfig& config);
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  /// Takes the next received state sample, waiting at most timeout_ms. false on timeout.
  bool take_state(msg::ExoState& out, int timeout_ms);
  /// Takes the next received event without waiting.
  bool take_event(msg::FaultEvent& out);
  int matched_state_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hesa::dds

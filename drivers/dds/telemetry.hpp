// Telemetry over Fast DDS: the controller's state per tick (best-effort keep-last by default;
// reliable keep-all as a deployment's choice for a recording monitor), fault events (reliable,
// keep-all) and per-device health (best-effort keep-last, a few times a second), published from
// the telemetry thread only (S17: the control thread hands snapshots over through an SPSC queue
// and never calls into DDS).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "common/tick.hpp"
#include "drivers/dds/participant.hpp"

namespace hesa::msg {
class ExoState;
class FaultEvent;
class DeviceHealth;
}  // namespace hesa::msg

namespace hesa::dds {

struct LoopStatsValues {
  std::uint64_t overruns = 0;
  double wake_latency_median_us = 0.0;
  double wake_latency_max_us = 0.0;
  double step_time_max_us = 0.0;
  std::uint64_t telemetry_dropped = 0;
};

/// One device's health as the telemetry thread publishes it (rt/hesa/health).
struct DeviceHealthValues {
  DeviceId device = DeviceId::kTorso;
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  bool connected = true;
  double rate_hz = 0.0;
  std::uint64_t samples = 0;
  std::uint64_t lost = 0;
  std::uint64_t dropped = 0;
  std::uint64_t crc_errors = 0;
  double last_sample_age_ms = -1.0;  ///< -1 before the first valid sample
  bool stale = true;
};

/// A command's acknowledgement on rt/hesa/events: a FaultEvent of kind "command" named
/// "<command> accepted" or "<command> refused", code = the command's sequence.
struct CommandAckValues {
  std::uint64_t tick = 0;     ///< the control tick that took (applied or refused) the command
  std::int64_t stamp_ns = 0;  ///< that tick's time (CLOCK_MONOTONIC of the controller)
  std::string command;        ///< start, stop, estop, reset, set
  bool accepted = false;
  std::uint64_t sequence = 0;
  std::string operator_id;
  std::string reason;      ///< why refused, or what it did
  double value = 0.0;      ///< the refused value (set), else 0
  double threshold = 0.0;  ///< the limit it broke (set), else 0
};

/// How the state topic is delivered. Best-effort (default): a slow or stopped reader loses
/// samples and never holds the writer back. Reliable: keep-all with `reliable_history_samples`
/// unacknowledged samples at most; a write on a full history waits up to `max_blocking_s` for an
/// acknowledgement, then fails (counted). That wait is on the telemetry thread only.
struct StateQos {
  bool reliable = false;
  double max_blocking_s = 0.05;
  int reliable_history_samples = 500;
};

/// Fills a state message from a tick snapshot (angles to degrees, names of mode and faults).
void to_message(const TickOutput& tick, const LoopStatsValues& loop, msg::ExoState& out);
void to_message(const Event& event, msg::FaultEvent& out);
void to_message(const DeviceHealthValues& health, msg::DeviceHealth& out);
void to_message(const CommandAckValues& ack, msg::FaultEvent& out);

class TelemetryPublisher {
 public:
  explicit TelemetryPublisher(const ParticipantConfig& config, const StateQos& state_qos = {});
  ~TelemetryPublisher();
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  /// Telemetry thread only. Returns false when Fast DDS refused the write.
  bool publish(const TickOutput& tick, const LoopStatsValues& loop);
  bool publish(const Event& event);
  bool publish(const DeviceHealthValues& health);
  bool publish(const CommandAckValues& ack);
  /// Number of state readers matched so far (discovery).
  int matched_state_readers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Which writer published a received sample (its DDS publication handle: the writer's GUID).
using WriterId = std::array<std::uint8_t, 16>;

class TelemetrySubscriber {
 public:
  /// `reliable_state`: ask for reliable state delivery (matches a reliable writer and holds it
  /// back while this reader has not acknowledged; a best-effort reader never does).
  explicit TelemetrySubscriber(const ParticipantConfig& config, bool reliable_state = false);
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  /// Takes the next received state sample, waiting at most timeout_ms. false on timeout.
  /// `writer`, when given, is set to the publishing writer's id.
  bool take_state(msg::ExoState& out, int timeout_ms, WriterId* writer = nullptr);
  /// Takes the next received event without waiting.
  bool take_event(msg::FaultEvent& out);
  /// Takes the next received device-health sample without waiting.
  bool take_health(msg::DeviceHealth& out);
  int matched_state_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hesa::dds

// The operator station's commands on their way to the control thread and their
// acknowledgements on the way back (S16, S18, S35, S37):
//
//   DDS command thread                 control thread                  telemetry thread
//   CommandIntake::take()  ─► CommandQueue ─► StationOperator::command() ─► AckQueue ─►
//   rt/hesa/events parses, checks the sequence and       applies it at the tick (start, describe():
//   the ack's a parameter change (S37, like the     stop, e-stop, reset, parameters)   text device
//   file); refusals travel as      or refuses it from the mode; the text link from the messages'
//   arrival
//
// Both queues are the lock-free SPSC ring (common/spsc_queue.hpp) of plain fixed-size values:
// the control thread never waits, allocates or formats text.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "common/spsc_queue.hpp"
#include "controller/assist_strategy.hpp"
#include "drivers/dds/command.hpp"
#include "safety/supervisor_types.hpp"

namespace hesa {

enum class StationCommand : std::uint8_t {
  kStart,
  kStop,
  kEmergencyStop,
  kReset,
  kSet,
  kHeartbeat
};
/// "start", "stop", "estop", "reset", "set", "heartbeat".
const char* station_command_name(StationCommand command) noexcept;

inline constexpr std::size_t kOperatorIdCapacity = 32;  ///< 31 characters and the NUL
inline constexpr std::size_t kReasonCapacity = 240;
using OperatorId = std::array<char, kOperatorIdCapacity>;
using ReasonText = std::array<char, kReasonCapacity>;

/// One command as the command thread hands it to the control thread.
struct StationMessage {
  StationCommand command = StationCommand::kHeartbeat;
  std::uint64_t sequence = 0;
  OperatorId operator_id{};
  std::int64_t received_ns = 0;  ///< CLOCK_MONOTONIC when the command thread took it
  std::int64_t sent_ns = 0;      ///< the sender's CLOCK_MONOTONIC at its write
  bool refused = false;          ///< refused already (parse, sequence, S37): `reason` says why
  ReasonText reason{};
  double value = 0.0;               ///< refused set: the value
  double threshold = 0.0;           ///< refused set: the range end it broke
  controller::AssistConfig assist;  ///< kSet: the whole new parameter set, checked (S37)
};

/// Why the control thread refused a command (the telemetry thread writes the text).
enum class AckCode : std::uint8_t {
  kApplied = 0,
  kRefusedEarly,       ///< refused on the command thread: StationMessage::reason
  kEmergencyStopHeld,  ///< start while the e-stop is held
  kFaultLatched,       ///< start in fault
  kNotInStandby,       ///< start in boot or calibrating
  kAlreadyAssisting,
  kStartPending,    ///< a second start before the first one took effect
  kPreAssist,       ///< start refused by the pre-assist checks (S25): `failures`
  kCancelled,       ///< start withdrawn by a stop or an e-stop in the same tick
  kNotAssisting,    ///< stop while not assisting
  kNothingToReset,  ///< reset with no fault and no e-stop held
  kResetRefused,    ///< reset refused: fault conditions still present (`faults`)
};

/// One acknowledgement, from the control thread.
struct StationAck {
  StationCommand command = StationCommand::kStart;
  std::uint64_t sequence = 0;
  OperatorId operator_id{};
  AckCode code = AckCode::kApplied;
  std::uint64_t tick = 0;     ///< the tick that took it (TickOutput::tick of that tick)
  std::int64_t stamp_ns = 0;  ///< that tick's time
  std::int64_t sent_ns = 0;   ///< the sender's write time (latency figures)
  Mode mode = Mode::kBoot;    ///< the mode the command met
  safety::PreAssistFailures failures;
  FaultSet faults;
  std::uint64_t revision = 0;  ///< set: the parameter set's revision
  double value = 0.0;
  double threshold = 0.0;
  ReasonText reason{};  ///< kRefusedEarly
};

using CommandQueue = SpscQueue<StationMessage, 64>;
using AckQueue = SpscQueue<StationAck, 256>;

/// The command thread's half: parses a received command, checks its sequence per operator and
/// a parameter change against the running config exactly like the device file (S37:
/// check_strategy_change()), and queues it for the control thread. Not rt-safe (strings).
class CommandIntake {
 public:
  CommandIntake(const HesaConfig& running, CommandQueue& queue);
  /// Handles one received command; `received_ns` on CLOCK_MONOTONIC.
  void take(const dds::CommandValues& command, std::int64_t received_ns);
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  /// Applies "KEY=VALUE[;KEY=VALUE]" to a copy of the current parameters; "" or the refusal.
  std::string apply_parameters(const std::string& text, controller::AssistConfig& next,
                               double& value, double& threshold) const;

  HesaConfig running_;
  controller::AssistConfig current_;  ///< the last parameter set queued
  CommandQueue& queue_;
  std::map<std::string, std::uint64_t> last_sequence_;
  std::atomic<std::uint64_t> dropped_{0};
};

/// The acknowledgement as published: command name, accepted, the reason's text.
dds::CommandAckValues describe(const StationAck& ack, const controller::AssistConfig& config);

}  // namespace hesa

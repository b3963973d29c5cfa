// The operator commands over Fast DDS (rt/hesa/command, OperatorCommand.idl): the controller's
// receiver, whose own thread hands each command to a handler (the control thread never calls
// into DDS: the handler queues what it decided into a lock-free queue, S17), and the operator
// station's sender, which writes commands and waits for their acknowledgement on rt/hesa/events.
// Both reliable and volatile: a command written before a controller started is never applied.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "drivers/dds/participant.hpp"
#include "drivers/dds/telemetry.hpp"

namespace hesa::dds {

/// One command as written on rt/hesa/command.
struct CommandValues {
  std::uint64_t sequence = 0;
  std::string operator_id;
  std::string command;     ///< start, stop, estop, reset, set, heartbeat
  std::string parameters;  ///< set: KEY=VALUE[;KEY=VALUE...]
  std::int64_t sent_ns = 0;
};

/// The controller's side: a reader on rt/hesa/command and one thread that waits for samples and
/// calls `handler` for each, in arrival order, on that thread only (one producer).
class CommandReceiver {
 public:
  using Handler = std::function<void(const CommandValues&)>;
  /// Throws std::runtime_error when Fast DDS refuses the participant or the reader.
  CommandReceiver(const ParticipantConfig& config, Handler handler);
  ~CommandReceiver();  ///< stops the thread (within 50 ms) before the reader goes
  CommandReceiver(const CommandReceiver&) = delete;
  CommandReceiver& operator=(const CommandReceiver&) = delete;
  int matched_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The operator station's side (`hesa op`): a writer on rt/hesa/command and a reader of the
/// acknowledgements on rt/hesa/events.
class CommandSender {
 public:
  explicit CommandSender(const ParticipantConfig& config);
  ~CommandSender();
  CommandSender(const CommandSender&) = delete;
  CommandSender& operator=(const CommandSender&) = delete;

  /// Waits until a controller's command reader and event writer are matched; false on timeout.
  bool wait_for_controller(double timeout_s);
  /// Writes one command; false when Fast DDS refused the write.
  bool send(const CommandValues& command);
  /// Waits for the acknowledgement of (operator_id, sequence); false on timeout.
  bool wait_ack(const std::string& operator_id, std::uint64_t sequence, double timeout_s,
                CommandAckValues& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hesa::dds

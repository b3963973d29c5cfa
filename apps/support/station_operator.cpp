#include "apps/support/station_operator.hpp"

#include <algorithm>
#include <cmath>

namespace hesa {

StationOperator::StationOperator(controller::Cycle& cycle, CommandQueue& commands, AckQueue& acks,
                                 const Options& options) noexcept
    : cycle_(cycle),
      commands_(commands),
      acks_(acks),
      options_(options),
      alive_ns_(static_cast<std::int64_t>(std::llround(kLinkAliveS * 1e9))) {}

// rt-safe
bool StationOperator::commanding(const OperatorId& id) const noexcept {
  if (commanding_[0] == '\0') return true;
  for (std::size_t i = 0; i < kOperatorIdCapacity; ++i) {
    if (id[i] != commanding_[i]) return false;
    if (id[i] == '\0') return true;
  }
  return true;
}

// rt-safe
void StationOperator::ack(const StationAck& a) noexcept {
  if (!acks_.try_push(a)) ++acks_dropped_;
}

// rt-safe. The acknowledgement's fields that name the command and when it was taken.
StationAck StationOperator::acknowledgement(const StationMessage& m) const noexcept {
  StationAck a;
  a.command = m.command;
  a.sequence = m.sequence;
  a.operator_id = m.operator_id;
  a.sent_ns = m.sent_ns;
  a.tick = tick_;
  a.stamp_ns = now_ns_;
  return a;
}

// rt-safe
void StationOperator::ack(const StationMessage& m, AckCode code, const TickOutput& last) noexcept {
  StationAck a = acknowledgement(m);
  a.code = code;
  a.mode = last.mode;
  a.faults = last.faults;
  a.revision = m.command == StationCommand::kSet ? m.assist.revision : 0;
  if (code == AckCode::kRefusedEarly) {
    a.reason = m.reason;
    a.value = m.value;
    a.threshold = m.threshold;
  }
  ack(a);
}

// rt-safe. One command at the tick about to run; `last` is the previous tick's output.
void StationOperator::handle(const StationMessage& m, const TickOutput& last) noexcept {
  if (commanding(m.operator_id)) {
    seen_ = true;
    last_seen_ns_ = std::max(last_seen_ns_, m.received_ns);
  }
  if (m.command == StationCommand::kHeartbeat) return;
  if (m.refused) {
    ack(m, AckCode::kRefusedEarly, last);
    return;
  }
  switch (m.command) {
    case StationCommand::kStart: {
      AckCode refusal = AckCode::kApplied;
      if (emergency_stop_) {
        refusal = AckCode::kEmergencyStopHeld;
      } else if (last.mode == Mode::kFault) {
        refusal = AckCode::kFaultLatched;
      } else if (last.mode == Mode::kAssist) {
        refusal = AckCode::kAlreadyAssisting;
      } else if (start_pending_) {
        refusal = AckCode::kStartPending;
      } else if (last.mode != Mode::kStandby) {
        refusal = AckCode::kNotInStandby;
      }
      if (refusal != AckCode::kApplied) {
        ack(m, refusal, last);
        return;
      }
      assist_ = true;
      commanding_ = m.operator_id;
      seen_ = true;
      last_seen_ns_ = std::max(last_seen_ns_, m.received_ns);
      start_pending_ = true;
      pending_start_ = acknowledgement(m);
      return;
    }
    case StationCommand::kStop:
      if (!assist_ && last.mode != Mode::kAssist) {
        ack(m, AckCode::kNotAssisting, last);
        return;
      }
      assist_ = false;
      ack(m, AckCode::kApplied, last);
      return;
    case StationCommand::kEmergencyStop:
      emergency_stop_ = true;
      assist_ = false;
      ack(m, AckCode::kApplied, last);
      return;
    case StationCommand::kReset:
      if (!emergency_stop_ && last.mode != Mode::kFault) {
        ack(m, AckCode::kNothingToReset, last);
        return;
      }
      emergency_stop_ = false;
      reset_edge_ = true;
      reset_pending_ = true;
      pending_reset_ = acknowledgement(m);
      return;
    case StationCommand::kSet:
      cycle_.request_assist_parameters(m.assist);
      ack(m, AckCode::kApplied, last);
      return;
    case StationCommand::kHeartbeat:
      return;
  }
}

// rt-safe
void StationOperator::command(std::int64_t now_ns, const TickOutput& last,
                              OperatorCommand& op) noexcept {
  tick_ = cycle_.state().tick;
  now_ns_ = now_ns;
  // The outcome of the previous tick's start and reset.
  if (start_pending_) {
    start_pending_ = false;
    StationAck& a = pending_start_;
    a.mode = last.mode;
    a.faults = last.faults;
    if (!assist_) {
      a.code = AckCode::kCancelled;
    } else if (last.mode == Mode::kAssist) {
      a.code = AckCode::kApplied;
    } else {
      a.code = AckCode::kPreAssist;
      a.failures = cycle_.pre_assist_failures();
      assist_ = false;
    }
    ack(a);
  } else if (assist_ && last.mode != Mode::kAssist) {
    assist_ = false;  // S35: stopped, faulted or the link was lost: a new start is needed
  }
  if (reset_pending_) {
    reset_pending_ = false;
    pending_reset_.mode = last.mode;
    pending_reset_.faults = last.faults;
    pending_reset_.code = last.mode == Mode::kFault ? AckCode::kResetRefused : AckCode::kApplied;
    ack(pending_reset_);
  }
  reset_edge_ = false;  // one tick long: the supervisor acts on its rising edge
  StationMessage m;
  while (commands_.try_pop(m)) handle(m, last);

  op.assist = assist_;
  op.emergency_stop = emergency_stop_ || (options_.emergency_stop != nullptr &&
                                          options_.emergency_stop->load(std::memory_order_relaxed));
  op.reset = reset_edge_;
  if (options_.reset_toggle != nullptr) {
    const bool t = options_.reset_toggle->load(std::memory_order_relaxed);
    if (t != last_toggle_) op.reset = true;
    last_toggle_ = t;
  }
  op.link_alive = seen_ && now_ns - last_seen_ns_ <= alive_ns_;
}

}  // namespace hesa

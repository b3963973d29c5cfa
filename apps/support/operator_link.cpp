#include "apps/support/operator_link.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "apps/support/config_limits.hpp"
#include "common/schema.hpp"
#include "drivers/log/replay_out.hpp"

namespace hesa {

namespace {

template <std::size_t N>
void copy_text(std::array<char, N>& to, const std::string& from) noexcept {
  const std::size_t n = std::min(from.size(), N - 1);
  std::memcpy(to.data(), from.data(), n);
  to[n] = '\0';
}

template <std::size_t N>
std::string text(const std::array<char, N>& a) {
  return std::string(a.data(), strnlen(a.data(), N));
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool parse_command(const std::string& name, StationCommand& out) {
  for (StationCommand c :
       {StationCommand::kStart, StationCommand::kStop, StationCommand::kEmergencyStop,
        StationCommand::kReset, StationCommand::kSet, StationCommand::kHeartbeat}) {
    if (name == station_command_name(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

/// The field `key` (path under the section, "hesa_phase.peak_torque") or null.
schema::Field* find_key(schema::Section& section, const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) {
    for (schema::Field& f : section.fields()) {
      if (f.key == key) return &f;
    }
    return nullptr;
  }
  for (schema::Section& s : section.sections()) {
    if (s.key() == key.substr(0, dot)) return find_key(s, key.substr(dot + 1));
  }
  return nullptr;
}

}  // namespace

const char* station_command_name(StationCommand c) noexcept {
  switch (c) {
    case StationCommand::kStart:
      return "start";
    case StationCommand::kStop:
      return "stop";
    case StationCommand::kEmergencyStop:
      return "estop";
    case StationCommand::kReset:
      return "reset";
    case StationCommand::kSet:
      return "set";
    case StationCommand::kHeartbeat:
      return "heartbeat";
  }
  return "unknown";
}

CommandIntake::CommandIntake(const HesaConfig& running, CommandQueue& queue)
    : running_(running), current_(running.cycle.assist), queue_(queue) {}

std::string CommandIntake::apply_parameters(const std::string& text_in,
                                            controller::AssistConfig& next, double& value,
                                            double& threshold) const {
  next = current_;
  schema::Section assist("assist", "");
  controller::describe(assist, next);
  next = current_;  // describe() wrote the schema defaults into its target
  if (text_in.empty()) return "set needs KEY=VALUE (e.g. assist.hesa_phase.peak_torque=0.06)";
  std::size_t begin = 0;
  while (begin <= text_in.size()) {
    std::size_t end = text_in.find(';', begin);
    if (end == std::string::npos) end = text_in.size();
    const std::string item = text_in.substr(begin, end - begin);
    begin = end + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) return "'" + item + "' is not KEY=VALUE";
    const std::string key = item.substr(0, eq);
    const std::string v = item.substr(eq + 1);
    if (key.rfind("assist.", 0) != 0) {
      return key + ": only assist.* keys change during a run (the others need a restart)";
    }
    const std::string sub = key.substr(7);
    if (sub == "bench_mode" || sub.rfind("bench.", 0) == 0) {
      return key + ": bench mode is set in the device file only";
    }
    schema::Field* f = find_key(assist, sub);
    if (f == nullptr) return key + ": no such key (see `hesa config schema`)";
    if (f->real != nullptr || f->integer != nullptr) {
      errno = 0;
      char* stop = nullptr;
      const double d = std::strtod(v.c_str(), &stop);
      if (v.empty() || stop == nullptr || *stop != '\0' || errno != 0 || !std::isfinite(d)) {
        return key + " = '" + v + "' is not a finite number";
      }
      if (d < f->min || d > f->max) {
        value = d;
        threshold = d < f->min ? f->min : f->max;
        return key + " = " + number(d) + " is outside its allowed range [" + number(f->min) + ", " +
               number(f->max) + "]";
      }
      if (f->integer != nullptr) {
        if (d != std::floor(d)) return key + " = " + v + " is not an integer";
        *f->integer = static_cast<std::int64_t>(d);
      } else {
        *f->real = d;
      }
    } else if (f->boolean != nullptr) {
      if (v != "true" && v != "false") return key + " = '" + v + "': true or false";
      *f->boolean = v == "true";
    } else if (f->choice) {
      std::size_t i = 0;
      while (i < f->choices.size() && f->choices[i] != v) ++i;
      if (i == f->choices.size()) {
        std::string all;
        for (const auto& c : f->choices) all += (all.empty() ? "" : ", ") + c;
        return key + " = '" + v + "' is not one of " + all;
      }
      *f->choice = i;
    } else {
      return key + ": this key cannot change during a run";
    }
  }
  return check_strategy_change(running_, next);
}

void CommandIntake::take(const dds::CommandValues& c, std::int64_t received_ns) {
  StationMessage m;
  m.sequence = c.sequence;
  copy_text(m.operator_id, c.operator_id);
  m.received_ns = received_ns;
  m.sent_ns = c.sent_ns;
  std::string refusal;
  if (!parse_command(c.command, m.command)) {
    m.command = StationCommand::kStart;  // the ack names what was asked below
    refusal = "unknown command '" + c.command + "' (start, stop, estop, reset, set, heartbeat)";
  } else if (c.operator_id.empty() || c.operator_id.size() >= kOperatorIdCapacity) {
    refusal = "operator_id must have 1 to 31 characters";
  } else if (m.command != StationCommand::kHeartbeat) {
    auto [it, first] = last_sequence_.try_emplace(c.operator_id, c.sequence);
    if (!first && c.sequence <= it->second) {
      refusal = "sequence " + std::to_string(c.sequence) + " is not after " +
                std::to_string(it->second) + ", the last one from " + c.operator_id +
                " (a repeated or stale command)";
    } else {
      it->second = c.sequence;
    }
  }
  if (refusal.empty() && m.command == StationCommand::kSet) {
    refusal = apply_parameters(c.parameters, m.assist, m.value, m.threshold);
    m.assist.revision = c.sequence;
  }
  if (!refusal.empty()) {
    if (m.command == StationCommand::kHeartbeat) return;  // never acknowledged
    m.refused = true;
    copy_text(m.reason, refusal);
  }
  if (!queue_.try_push(m)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (m.command == StationCommand::kSet && !m.refused) current_ = m.assist;
}

dds::CommandAckValues describe(const StationAck& a, const controller::AssistConfig& config) {
  dds::CommandAckValues v;
  v.tick = a.tick;
  v.stamp_ns = a.stamp_ns;
  v.command = station_command_name(a.command);
  v.accepted = a.code == AckCode::kApplied;
  v.sequence = a.sequence;
  v.operator_id = text(a.operator_id);
  v.value = a.value;
  v.threshold = a.threshold;
  const std::string mode(mode_name(a.mode));
  switch (a.code) {
    case AckCode::kApplied:
      switch (a.command) {
        case StationCommand::kStart:
          v.reason =
              "assisting: ramps in over assist.ramp_in_s = " + number(config.ramp_in_s) + " s";
          break;
        case StationCommand::kStop:
          v.reason =
              "assistance withdrawn: the torque ramps to zero (rate-limited, S4), then "
              "standby";
          break;
        case StationCommand::kEmergencyStop:
          v.reason = "emergency stop: zero torque from this tick, latched until reset (S16)";
          break;
        case StationCommand::kReset:
          v.reason = "fault cleared: calibrating again (stand still), then a new start (S14)";
          break;
        case StationCommand::kSet:
          v.reason = "parameter set " + std::to_string(a.revision) +
                     " takes effect at each leg's next stride boundary, ramping in (S5)";
          break;
        case StationCommand::kHeartbeat:
          break;
      }
      break;
    case AckCode::kRefusedEarly:
      v.reason = text(a.reason);
      break;
    case AckCode::kEmergencyStopHeld:
      v.reason = "the emergency stop is held: reset first";
      break;
    case AckCode::kFaultLatched:
      v.reason = "mode fault (latched: " + log::format_faults(a.faults) + "): reset first (S14)";
      break;
    case AckCode::kNotInStandby:
      v.reason = "mode " + mode + ": start is accepted in standby only";
      break;
    case AckCode::kAlreadyAssisting:
      v.reason = "already assisting";
      break;
    case AckCode::kStartPending:
      v.reason = "a start is already being applied";
      break;
    case AckCode::kPreAssist: {
      std::string names;
      for (std::size_t b = 0; b < safety::kPreAssistCheckCount; ++b) {
        const auto check = static_cast<safety::PreAssistCheck>(1u << b);
        if (!a.failures.test(check)) continue;
        names += (names.empty() ? "" : ", ") + std::string(safety::pre_assist_check_name(check));
      }
      v.reason = "pre-assist checks failed (S25): " + (names.empty() ? "none named" : names) +
                 " (mode " + mode + ")";
      break;
    }
    case AckCode::kCancelled:
      v.reason = "withdrawn by a stop or an emergency stop in the same tick";
      break;
    case AckCode::kNotAssisting:
      v.reason = "mode " + mode + ": not assisting";
      break;
    case AckCode::kNothingToReset:
      v.reason = "mode " + mode + ": no fault latched and no emergency stop held";
      break;
    case AckCode::kResetRefused:
      v.reason = "still in fault (latched: " + log::format_faults(a.faults) +
                 "): a fault condition is still present; clear it, then reset (S14)";
      break;
  }
  return v;
}

}  // namespace hesa

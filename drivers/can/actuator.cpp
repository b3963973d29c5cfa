#include "drivers/can/actuator.hpp"

#include <cstdio>

namespace hesa::can {

const char* actuator_state_name(ActuatorState s) noexcept {
  switch (s) {
    case ActuatorState::kDisabled: return "disabled";
    case ActuatorState::kStarting: return "starting";
    case ActuatorState::kEnabled: return "enabled";
    case ActuatorState::kFault: return "fault";
    case ActuatorState::kNoResponse: return "no response";
    case ActuatorState::kStartFailed: return "start-up failed";
  }
  return "?";
}

std::string describe_status(const ActuatorStatus& st, std::int64_t now_ns) {
  char buf[160];
  std::string s;
  s += "state ";
  s += actuator_state_name(st.state);
  if (st.drive_fault) {
    std::snprintf(buf, sizeof buf, ", drive error code 0x%04X", st.error_code);
    s += buf;
  }
  s += "; last sent: ";
  s += st.tx_frames > 0 ? to_string(st.last_sent) : std::string("nothing");
  if (st.tx_failures > 0) {
    std::snprintf(buf, sizeof buf, " (%llu sends failed)",
                  static_cast<unsigned long long>(st.tx_failures));
    s += buf;
  }
  s += "; last received from it: ";
  if (st.frames.accepted() > 0) {
    s += to_string(st.last_accepted);
    std::snprintf(buf, sizeof buf, " %.1f ms ago (%u frames accepted)",
                  static_cast<double>(now_ns - st.last_rx_ns) * 1e-6, st.frames.accepted());
    s += buf;
  } else {
    s += "nothing";
  }
  if (st.frames.rejected() > 0) {
    std::snprintf(buf, sizeof buf, "; %u frames rejected (", st.frames.rejected());
    s += buf;
    bool first = true;
    for (std::size_t i = 1; i < kRejectKinds; ++i) {
      if (st.frames.count[i] == 0) continue;
      std::snprintf(buf, sizeof buf, "%s%u %s", first ? "" : ", ", st.frames.count[i],
                    kRejectNames[i].data());
      s += buf;
      first = false;
    }
    s += "), last: " + to_string(st.last_rejected);
  }
  return s;
}

}  // namespace hesa::can

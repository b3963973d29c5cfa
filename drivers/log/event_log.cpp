#include "drivers/log/event_log.hpp"

#include <ostream>

namespace hesa::log {

std::string_view event_kind_name(EventKind k) noexcept {
  switch (k) {
    case EventKind::kFault:
      return "fault";
    case EventKind::kLimit:
      return "limit";
    case EventKind::kModeChange:
      return "mode_change";
    case EventKind::kRefused:
      return "refused";
    case EventKind::kStorage:
      return "storage";
  }
  return "unknown";
}

std::string event_code_name(const Event& e) {
  switch (e.kind) {
    case EventKind::kFault:
      return std::string(fault_name(static_cast<Fault>(e.code)));
    case EventKind::kLimit:
      return std::string(limit_name(static_cast<Limit>(static_cast<std::uint32_t>(e.code))));
    case EventKind::kModeChange:
    case EventKind::kRefused: {
      const auto from = static_cast<std::size_t>((e.code >> 8) & 0xff);
      const auto to = static_cast<std::size_t>(e.code & 0xff);
      if (from < kModeCount && to < kModeCount) {
        return std::string(kModeNames[from]) + "->" + std::string(kModeNames[to]);
      }
      return "unknown";
    }
    case EventKind::kStorage:
      return "recording_stopped";
  }
  return "unknown";
}

EventLogWriter::EventLogWriter(std::ostream& os) : out_(os) {
  out_.text(kEventLogMagic);
  out_.end_line();
  out_.text("tick,t_ns,kind,name,code,side,device,value,threshold");
  out_.end_line();
}

void EventLogWriter::write(const Event& e) {
  out_.integer(static_cast<std::int64_t>(e.tick));
  out_.ch(',');
  out_.integer(e.stamp_ns);
  out_.ch(',');
  out_.text(event_kind_name(e.kind));
  out_.ch(',');
  out_.text(event_code_name(e));
  out_.ch(',');
  out_.integer(static_cast<std::int64_t>(e.code));
  out_.ch(',');
  if (e.side >= 0) out_.text(kSideNames[static_cast<std::size_t>(e.side)]);
  out_.ch(',');
  if (e.device >= 0) out_.text(kDeviceNames[static_cast<std::size_t>(e.device)]);
  out_.ch(',');
  out_.number(e.value);
  out_.ch(',');
  out_.number(e.threshold);
  out_.end_line();
}

void EventLogWriter::write(const TickOutput& t) {
  for (std::uint8_t i = 0; i < t.event_count && i < kMaxEventsPerTick; ++i) write(t.events[i]);
  if (t.events_dropped > 0) {
    out_.integer(static_cast<std::int64_t>(t.tick));
    out_.ch(',');
    out_.integer(t.stamp_ns);
    out_.text(",dropped,events_dropped,");
    out_.integer(t.events_dropped);
    out_.text(",,,0,0");
    out_.end_line();
  }
}

void EventLogWriter::flush() { out_.flush(); }

}  // namespace hesa::log

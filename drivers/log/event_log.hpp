// event-log v1: every fault, limit activation, mode change and refused request of a run, one
// row per event, never decimated (S31). Written by `hesa sim`, `hesa run` and `hesa replay`.
//
//   # hesa event-log v1
//   tick,t_ns,kind,name,code,side,device,value,threshold
#pragma once

#include <iosfwd>
#include <string>

#include "common/tick.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kEventLogMagic = "# hesa event-log v1";

/// "fault", "limit", "mode_change", "refused", "storage".
std::string_view event_kind_name(EventKind kind) noexcept;
/// The fault or limit name, or "from->to" for mode changes and refusals.
std::string event_code_name(const Event& event);

class EventLogWriter {
 public:
  explicit EventLogWriter(std::ostream& os);
  /// Writes every event of the tick (and a row counting dropped events, if any).
  void write(const TickOutput& tick);
  void write(const Event& event);
  void flush();

 private:
  detail::TextOut out_;
};

}  // namespace hesa::log

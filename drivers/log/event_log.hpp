// event-log v1: every fault, limit activation, mode change and refused request of a run, one
// row per event, never decimated (S31). Written by `hesa sim`, `hesa run` and `hesa replay`.
//
//   # hesa event-log v1
//   tick,t_ns,kind,name,code,side,device,value,threshold,run_s,input
//
// run_s: seconds since the run's first tick; input: for a replayed log, FILE:LINE of the row
// that caused the event (or, for an event no row caused, such as a stream timeout, the device's
// last row before it), empty otherwise. Both were added to v1 after the first nine columns.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

#include "common/tick.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kEventLogMagic = "# hesa event-log v1";

/// "fault", "limit", "mode_change", "refused", "storage".
std::string_view event_kind_name(EventKind kind) noexcept;
/// The fault or limit name, or "from->to" for mode changes and refusals.
std::string event_code_name(const Event& event);

/// One line saying what an event found, for people: "sample_loss: thigh_right at 4.656 s of the
/// run (tick 2328): seq jumped by 65536 ..." (the fault or limit, the device or side, the time
/// since `run_start_ns`, the value with its unit and the limit).
std::string describe_event(const Event& event, std::int64_t run_start_ns);

/// Where an event's cause is in the shell's input (a replay's raw log): "FILE:LINE" or "".
class EventInputs {
 public:
  virtual ~EventInputs() = default;
  virtual std::string row(const Event& event) const = 0;
};

class EventLogWriter {
 public:
  explicit EventLogWriter(std::ostream& os);
  /// Writes every event of the tick (and a row counting dropped events, if any). The first
  /// tick written is the run's start (run_s 0). `inputs` may be null.
  void write(const TickOutput& tick, const EventInputs* inputs = nullptr);
  void write(const Event& event, std::string_view input = {});
  void flush();

 private:
  detail::TextOut out_;
  bool started_ = false;
  std::int64_t run_start_ns_ = 0;
};

}  // namespace hesa::log

#include "drivers/can/bus.hpp"

namespace hesa::can {

BusState next_bus_state(BusState current, const CanFrame& f) noexcept {
  if (!f.error) return note_data_frame(current);
  const std::uint32_t cls = f.id;
  if ((cls & kErrBusOff) != 0) return BusState::kBusOff;
  if ((cls & kErrRestarted) != 0) return BusState::kRestarted;
  if (current == BusState::kBusOff) return current;  // only a restart leaves bus-off
  if ((cls & kErrController) != 0 && f.length >= 2) {
    const std::uint8_t d = f.data[1];
    if ((d & (kErrCtrlRxPassive | kErrCtrlTxPassive)) != 0) return BusState::kPassive;
    if ((d & (kErrCtrlRxWarning | kErrCtrlTxWarning)) != 0) return BusState::kWarning;
    if ((d & kErrCtrlActive) != 0) return BusState::kActive;
  }
  return current;
}

CanFrame make_error_frame(std::uint32_t error_class, std::uint8_t controller_detail) noexcept {
  CanFrame f;
  f.error = true;
  f.id = error_class;
  f.length = 8;
  f.data[1] = controller_detail;
  return f;
}

const char* bus_state_name(BusState s) noexcept {
  switch (s) {
    case BusState::kActive: return "error-active";
    case BusState::kWarning: return "error-warning";
    case BusState::kPassive: return "error-passive";
    case BusState::kBusOff: return "bus-off";
    case BusState::kRestarted: return "restarted";
  }
  return "?";
}

}  // namespace hesa::can

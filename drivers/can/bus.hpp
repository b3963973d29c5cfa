// The transport interface every CAN user talks to: SocketCanBus (socketcan_bus.hpp) on the
// device and in the kernel tests, InProcessBus endpoints (in_process_bus.hpp) in simulation and
// unit tests. A bus only moves frames and reports its state; it never decodes a payload.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/tick.hpp"
#include "drivers/can/can_frame.hpp"

namespace hesa::can {

enum class TxResult : std::uint8_t {
  kOk = 0,
  kQueueFull,  ///< the transmit queue had no room: the frame was dropped, not retried (the next
               ///< tick sends a fresh command); counted in BusCounters::tx_queue_full
  kError,      ///< any other failure (interface down, bad frame); counted in tx_errors
};

/// Accept a frame when (frame.id & mask) == (id & mask) (SocketCAN semantics, standard ids).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};
inline constexpr std::size_t kMaxFilters = 16;

struct BusCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_queue_full = 0;
  std::uint64_t tx_errors = 0;
  std::uint64_t rx_frames = 0;        ///< data frames handed to the caller
  std::uint64_t rx_error_frames = 0;  ///< error frames absorbed into the bus state (S28)
  std::uint64_t rx_dropped = 0;       ///< frames the receive queue had to drop (overflow)
  std::uint64_t bus_off_events = 0;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  /// Queues one frame; never blocks. rt-safe.
  virtual TxResult send(const CanFrame& frame) noexcept = 0;
  /// Next data frame into `out`; waits at most timeout_ns (0: poll). Error frames are absorbed
  /// into state() and counted, never returned. Returns false when nothing arrived.
  /// rt-safe with timeout_ns = 0.
  virtual bool receive(CanFrame& out, std::int64_t timeout_ns) noexcept = 0;
  /// Replaces the receive filters (start-up only; count 0 = accept everything).
  virtual void set_filters(const CanFilter* filters, std::size_t count) = 0;
  /// The latest state learnt from error frames (S28). rt-safe.
  virtual BusState state() const noexcept = 0;
  virtual const BusCounters& counters() const noexcept = 0;
};

// ---- error frames → bus state (pure; the class bits are those of <linux/can/error.h>, checked
// against the kernel header in socketcan_bus.cpp) ---------------------------------------------
inline constexpr std::uint32_t kErrTxTimeout = 0x001;
inline constexpr std::uint32_t kErrLostArbitration = 0x002;
inline constexpr std::uint32_t kErrController = 0x004;  ///< details in data[1]
inline constexpr std::uint32_t kErrProtocol = 0x008;
inline constexpr std::uint32_t kErrTransceiver = 0x010;
inline constexpr std::uint32_t kErrAck = 0x020;
inline constexpr std::uint32_t kErrBusOff = 0x040;
inline constexpr std::uint32_t kErrBusError = 0x080;
inline constexpr std::uint32_t kErrRestarted = 0x100;
inline constexpr std::uint8_t kErrCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kErrCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kErrCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kErrCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kErrCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kErrCtrlTxPassive = 0x20;
inline constexpr std::uint8_t kErrCtrlActive = 0x40;

/// The state after one error frame (frame.error set, frame.id = error class bits). Bus-off
/// holds until a "restarted" report; restarted becomes active on the next "active" report or
/// the next data frame (see note_data_frame). rt-safe.
BusState next_bus_state(BusState current, const CanFrame& error_frame) noexcept;
/// A data frame arrived: a restarted controller is active again. rt-safe.
constexpr BusState note_data_frame(BusState current) noexcept {
  return current == BusState::kRestarted ? BusState::kActive : current;
}
/// An error frame as a controller would report it (tests, the in-process bus).
CanFrame make_error_frame(std::uint32_t error_class, std::uint8_t controller_detail = 0) noexcept;
const char* bus_state_name(BusState s) noexcept;

}  // namespace hesa::can

// Linux SocketCAN transport: a raw CAN socket bound to one interface. Only moves frames and
// returns error codes; the only file of drivers/can that includes a Linux header is its .cpp.
#pragma once

#include <string>
#include <vector>

#include "drivers/can/bus.hpp"

namespace hesa::can {

struct SocketCanOptions {
  std::string interface = "can0";
  std::vector<CanFilter> filters;  ///< empty: accept every data frame
  bool receive_own = false;        ///< CAN_RAW_RECV_OWN_MSGS
  bool error_frames = true;        ///< CAN_RAW_ERR_FILTER = all classes (S28)
};

class SocketCanBus final : public CanBus {
 public:
  /// Opens, configures and binds the socket; throws std::runtime_error naming the interface,
  /// the failing call and errno's text (e.g. "no such device: create it with `ip link add`").
  explicit SocketCanBus(const SocketCanOptions& options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// send(MSG_DONTWAIT): ENOBUFS/EAGAIN → kQueueFull (frame dropped, counted). rt-safe.
  TxResult send(const CanFrame& frame) noexcept override;
  /// ppoll() up to timeout_ns, then a non-blocking read; stamps CLOCK_MONOTONIC. Error frames
  /// update state() and are not returned. rt-safe with timeout_ns = 0.
  bool receive(CanFrame& out, std::int64_t timeout_ns) noexcept override;
  void set_filters(const CanFilter* filters, std::size_t count) override;
  BusState state() const noexcept override { return state_; }
  const BusCounters& counters() const noexcept override { return counters_; }

  int fd() const noexcept { return fd_; }
  const std::string& interface() const noexcept { return interface_; }
  /// errno of the last failed send or receive (0 if none).
  int last_errno() const noexcept { return last_errno_; }

 private:
  int fd_ = -1;
  std::string interface_;
  BusState state_ = BusState::kActive;
  BusCounters counters_;
  int last_errno_ = 0;
};

}  // namespace hesa::can

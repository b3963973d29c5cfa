// An in-process CAN "wire" with any number of endpoints, each a CanBus. For simulation and unit
// tests: single-threaded and deterministic (time is set by the caller, receive never waits),
// no allocation after the endpoints are created. Not thread-safe: one thread drives it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "drivers/can/bus.hpp"

namespace hesa::can {

class InProcessBus;

class InProcessEndpoint final : public CanBus {
 public:
  TxResult send(const CanFrame& frame) noexcept override;            // rt-safe
  bool receive(CanFrame& out, std::int64_t timeout_ns) noexcept override;  // rt-safe, never waits
  void set_filters(const CanFilter* filters, std::size_t count) override;
  BusState state() const noexcept override { return state_; }
  const BusCounters& counters() const noexcept override { return counters_; }

  /// Also receive this endpoint's own frames (CAN_RAW_RECV_OWN_MSGS).
  void set_receive_own(bool on) noexcept { receive_own_ = on; }
  /// Test hook: make send() report kQueueFull (a full transmit queue).
  void set_tx_queue_full(bool on) noexcept { tx_full_ = on; }
  std::size_t pending() const noexcept { return count_; }

 private:
  friend class InProcessBus;
  InProcessEndpoint(InProcessBus& bus, std::size_t capacity);
  bool accepts(const CanFrame& f) const noexcept;
  void deliver(const CanFrame& f) noexcept;

  InProcessBus& bus_;
  std::vector<CanFrame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  CanFilter filters_[kMaxFilters]{};
  std::size_t filter_count_ = 0;
  bool receive_own_ = false;
  bool tx_full_ = false;
  BusState state_ = BusState::kActive;
  BusCounters counters_;
};

class InProcessBus {
 public:
  explicit InProcessBus(std::size_t queue_capacity = 4096) : capacity_(queue_capacity) {}
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  /// A new endpoint (start-up only). The reference stays valid for the bus's lifetime.
  InProcessEndpoint& add_endpoint();
  /// The simulated time stamped on every delivered frame.
  void set_time_ns(std::int64_t now_ns) noexcept { now_ns_ = now_ns; }
  std::int64_t time_ns() const noexcept { return now_ns_; }
  /// Delivers an error frame to every endpoint, as a controller would report it (S28 tests).
  void inject_error(const CanFrame& error_frame) noexcept;
  /// Frames that crossed the wire (all endpoints), for bus-load accounting.
  std::uint64_t frames_on_wire() const noexcept { return frames_on_wire_; }

 private:
  friend class InProcessEndpoint;
  void broadcast(const InProcessEndpoint& from, const CanFrame& f) noexcept;

  std::size_t capacity_;
  std::vector<std::unique_ptr<InProcessEndpoint>> endpoints_;
  std::int64_t now_ns_ = 0;
  std::uint64_t frames_on_wire_ = 0;
};

}  // namespace hesa::can

#include "drivers/can/in_process_bus.hpp"

#include <stdexcept>

namespace hesa::can {

InProcessEndpoint::InProcessEndpoint(InProcessBus& bus, std::size_t capacity)
    : bus_(bus), ring_(capacity) {}

TxResult InProcessEndpoint::send(const CanFrame& frame) noexcept {
  if (tx_full_) {
    ++counters_.tx_queue_full;
    return TxResult::kQueueFull;
  }
  if (frame.length > kMaxDataBytes || state_ == BusState::kBusOff) {
    ++counters_.tx_errors;
    return TxResult::kError;
  }
  ++counters_.tx_frames;
  bus_.broadcast(*this, frame);
  return TxResult::kOk;
}

bool InProcessEndpoint::receive(CanFrame& out, std::int64_t /*timeout_ns*/) noexcept {
  while (count_ > 0) {
    const CanFrame f = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
    if (f.error) {
      ++counters_.rx_error_frames;
      const BusState before = state_;
      state_ = next_bus_state(state_, f);
      if (state_ == BusState::kBusOff && before != BusState::kBusOff) ++counters_.bus_off_events;
      continue;
    }
    state_ = note_data_frame(state_);
    ++counters_.rx_frames;
    out = f;
    return true;
  }
  return false;
}

void InProcessEndpoint::set_filters(const CanFilter* filters, std::size_t count) {
  if (count > kMaxFilters) {
    throw std::invalid_argument("InProcessEndpoint::set_filters: " + std::to_string(count) +
                                " filters given, at most " + std::to_string(kMaxFilters));
  }
  for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
  filter_count_ = count;
}

bool InProcessEndpoint::accepts(const CanFrame& f) const noexcept {
  if (f.error || filter_count_ == 0) return true;  // error frames follow the error mask: all
  for (std::size_t i = 0; i < filter_count_; ++i) {
    if ((f.id & filters_[i].mask) == (filters_[i].id & filters_[i].mask)) return true;
  }
  return false;
}

void InProcessEndpoint::deliver(const CanFrame& f) noexcept {
  if (!accepts(f)) return;
  if (count_ == ring_.size()) {
    ++counters_.rx_dropped;
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = f;
  ++count_;
}

InProcessEndpoint& InProcessBus::add_endpoint() {
  endpoints_.push_back(std::unique_ptr<InProcessEndpoint>(new InProcessEndpoint(*this, capacity_)));
  return *endpoints_.back();
}

void InProcessBus::broadcast(const InProcessEndpoint& from, const CanFrame& frame) noexcept {
  ++frames_on_wire_;
  CanFrame f = frame;
  f.stamp_ns = now_ns_;
  for (auto& e : endpoints_) {
    if (e.get() == &from && !from.receive_own_) continue;
    e->deliver(f);
  }
}

void InProcessBus::inject_error(const CanFrame& error_frame) noexcept {
  CanFrame f = error_frame;
  f.error = true;
  f.stamp_ns = now_ns_;
  for (auto& e : endpoints_) e->deliver(f);
}

}  // namespace hesa::can

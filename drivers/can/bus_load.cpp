#include "drivers/can/bus_load.hpp"

namespace hesa::can {

namespace {
void add(BusLoadEstimate& e, double per_s, std::uint32_t bytes) {
  e.frames_per_s += per_s;
  e.bits_per_s_nominal += per_s * frame_bits(bytes, false, false);
  e.bits_per_s_worst += per_s * frame_bits(bytes, false, true);
}
}  // namespace

BusLoadEstimate ak_mit_load(int drives, double rate_hz) noexcept {
  BusLoadEstimate e;
  add(e, drives * rate_hz, 8);  // commands
  add(e, drives * rate_hz, 8);  // replies
  return e;
}

BusLoadEstimate cia402_load(int drives, double rate_hz, double heartbeat_ms) noexcept {
  BusLoadEstimate e;
  add(e, rate_hz, 0);               // SYNC
  add(e, drives * rate_hz, 4);      // RPDO1 controlword + target torque
  add(e, drives * rate_hz, 4);      // TPDO1 statusword + actual torque
  add(e, drives * rate_hz, 8);      // TPDO2 position + velocity
  add(e, (drives + 1) * 1000.0 / heartbeat_ms, 1);  // heartbeats: host + drives
  return e;
}

}  // namespace hesa::can

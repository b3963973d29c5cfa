// Bus load of classic CAN traffic, counting real bit lengths: SOF, arbitration, control, data,
// CRC, delimiters, ACK, EOF and the 3-bit intermission, plus stuff bits. Worst-case stuffing
// follows Davis, Burns, Bril & Lukkien (2007): a frame with n data bytes and g stuffable header
// bits (34 standard, 54 extended) is g + 8n + 13 + floor((g + 8n − 1)/4) bits long. Pure.
#pragma once

#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace hesa::can {

/// Bits on the wire of one frame, including the 3-bit intermission.
constexpr std::uint32_t frame_bits(std::uint32_t data_bytes, bool extended,
                                   bool worst_case_stuffing) noexcept {
  const std::uint32_t g = extended ? 54u : 34u;
  const std::uint32_t n = data_bytes > 8 ? 8u : data_bytes;
  const std::uint32_t plain = g + 8u * n + 13u;
  return worst_case_stuffing ? plain + (g + 8u * n - 1u) / 4u : plain;
}
static_assert(frame_bits(8, false, true) == 135 && frame_bits(8, false, false) == 111);
static_assert(frame_bits(0, false, true) == 55 && frame_bits(0, false, false) == 47);

/// Accumulates the traffic actually sent (e.g. everything that crossed an InProcessBus).
class BusLoadMeter {
 public:
  void add(const CanFrame& f) noexcept {  // rt-safe
    ++frames_;
    bits_nominal_ += frame_bits(f.remote ? 0u : f.length, f.extended, false);
    bits_worst_ += frame_bits(f.remote ? 0u : f.length, f.extended, true);
  }
  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t bits_nominal() const noexcept { return bits_nominal_; }
  std::uint64_t bits_worst() const noexcept { return bits_worst_; }
  /// Share of a bus of `bitrate` over `duration_s` (1.0 = saturated).
  double share_worst(double duration_s, double bitrate) const noexcept {
    return static_cast<double>(bits_worst_) / (duration_s * bitrate);
  }
  double share_nominal(double duration_s, double bitrate) const noexcept {
    return static_cast<double>(bits_nominal_) / (duration_s * bitrate);
  }

 private:
  std::uint64_t frames_ = 0;
  std::uint64_t bits_nominal_ = 0;
  std::uint64_t bits_worst_ = 0;
};

/// The modelled traffic of `drives` drives at `rate_hz` (frames/s and bits/s, worst case).
struct BusLoadEstimate {
  double frames_per_s = 0.0;
  double bits_per_s_nominal = 0.0;
  double bits_per_s_worst = 0.0;
};
/// AK MIT: per drive and tick one 8-byte command and one 8-byte reply.
BusLoadEstimate ak_mit_load(int drives, double rate_hz) noexcept;
/// CiA 402 CST as configured here: per tick one SYNC (0 bytes); per drive RPDO1 (4), TPDO1 (4),
/// TPDO2 (8); heartbeats (1 byte) of the host and each drive every heartbeat_ms.
BusLoadEstimate cia402_load(int drives, double rate_hz, double heartbeat_ms) noexcept;

}  // namespace hesa::can

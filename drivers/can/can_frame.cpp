#include "drivers/can/can_frame.hpp"

#include <cstdio>

namespace hesa::can {

std::string to_string(const CanFrame& frame) {
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, frame.extended ? "0x%08X" : "0x%03X", frame.id);
  std::string s(buf, static_cast<std::size_t>(n));
  if (frame.error) s += " ERR";
  if (frame.remote) s += " RTR";
  n = std::snprintf(buf, sizeof buf, " [%u]", static_cast<unsigned>(frame.length));
  s.append(buf, static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < frame.length && i < kMaxDataBytes; ++i) {
    n = std::snprintf(buf, sizeof buf, " %02X", static_cast<unsigned>(frame.data[i]));
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

}  // namespace hesa::can

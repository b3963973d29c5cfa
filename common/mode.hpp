// The controller's mode machine states (owned by safety/Supervisor).
//
//   boot ──► calibrating ──► standby ⇄ assist
//     any ──► fault ──(operator reset, conditions clear)──► calibrating
//
// Legal transitions (everything else is refused and logged):
//   boot → calibrating        configuration loaded and valid, devices streaming
//   calibrating → standby     standing calibration finished
//   standby → assist          operator request and every pre-assist check (S25) passes
//   assist → standby          operator request, walking lost for long, link loss ramp done
//   standby → calibrating     operator asks for a new standing calibration
//   any → fault               a latched fault or an emergency stop (S13, S16)
//   fault → calibrating       explicit operator reset with every latched condition clear (S14)
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace hesa {

enum class Mode : std::uint8_t { kBoot = 0, kCalibrating, kStandby, kAssist, kFault };
inline constexpr std::size_t kModeCount = 5;

inline constexpr std::array<std::string_view, kModeCount> kModeNames = {
    "boot", "calibrating", "standby", "assist", "fault"};

constexpr std::string_view mode_name(Mode m) noexcept {
  return kModeNames[static_cast<std::size_t>(m)];
}

/// The transition table above, as a function. Self-transitions are not transitions.
constexpr bool is_legal_transition(Mode from, Mode to) noexcept {
  if (from == to) return false;
  if (to == Mode::kFault) return true;
  switch (from) {
    case Mode::kBoot: return to == Mode::kCalibrating;
    case Mode::kCalibrating: return to == Mode::kStandby;
    case Mode::kStandby: return to == Mode::kAssist || to == Mode::kCalibrating;
    case Mode::kAssist: return to == Mode::kStandby;
    case Mode::kFault: return to == Mode::kCalibrating;
  }
  return false;
}

}  // namespace hesa

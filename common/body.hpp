// The devices and sides of the exoskeleton.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace hesa {

/// The three standard yIMU devices (formats.md §1 names).
enum class DeviceId : std::uint8_t { kTorso = 0, kThighLeft = 1, kThighRight = 2 };
inline constexpr std::size_t kDeviceCount = 3;

enum class Side : std::uint8_t { kLeft = 0, kRight = 1 };
inline constexpr std::size_t kSideCount = 2;

constexpr std::size_t index(DeviceId id) noexcept { return static_cast<std::size_t>(id); }
constexpr std::size_t index(Side side) noexcept { return static_cast<std::size_t>(side); }

inline constexpr std::array<std::string_view, kDeviceCount> kDeviceNames = {
    "torso", "thigh_left", "thigh_right"};
inline constexpr std::array<std::string_view, kSideCount> kSideNames = {"left", "right"};

constexpr std::string_view device_name(DeviceId id) noexcept { return kDeviceNames[index(id)]; }
constexpr std::string_view side_name(Side side) noexcept { return kSideNames[index(side)]; }

/// Parses a standard device name; nullopt for anything else.
constexpr std::optional<DeviceId> device_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    if (kDeviceNames[i] == name) return static_cast<DeviceId>(i);
  }
  return std::nullopt;
}

constexpr DeviceId thigh_of(Side side) noexcept {
  return side == Side::kLeft ? DeviceId::kThighLeft : DeviceId::kThighRight;
}

}  // namespace hesa

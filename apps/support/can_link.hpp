// A CAN interface's link as the kernel reports it (rtnetlink RTM_GETLINK): present, up, kind
// (a CAN controller "can", a virtual bus "vcan"), bitrate and the controller's error state.
// Start-up only (allocates; one request and one answer on a netlink socket).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace hesa {

struct CanLinkInfo {
  bool exists = false;
  bool up = false;                ///< IFF_UP
  std::string kind;               ///< IFLA_INFO_KIND: "can", "vcan", ... ("" none reported)
  std::uint32_t bitrate_bps = 0;  ///< IFLA_CAN_BITTIMING's bitrate; 0: none reported
  bool has_state = false;         ///< IFLA_CAN_STATE reported
  std::uint32_t state = 0;        ///< linux/can/netlink.h `enum can_state`
  std::string error;              ///< why the kernel could not be asked ("" when it answered)
};

/// linux/can/netlink.h's `enum can_state` values.
inline constexpr std::uint32_t kCanStateErrorActive = 0;
inline constexpr std::uint32_t kCanStateErrorWarning = 1;
inline constexpr std::uint32_t kCanStateErrorPassive = 2;
inline constexpr std::uint32_t kCanStateBusOff = 3;
inline constexpr std::uint32_t kCanStateStopped = 4;
inline constexpr std::uint32_t kCanStateSleeping = 5;

/// "error-active", "error-warning", "error-passive", "bus-off", "stopped", "sleeping" (the
/// names `ip -details link` prints), "unknown" for any other value.
const char* can_state_name(std::uint32_t state) noexcept;

/// Fills `out` from one RTM_NEWLINK message (from its nlmsghdr on); false if `data` is not a
/// complete one. Attributes it does not know are skipped; a truncated attribute ends the walk.
bool parse_can_link_message(const void* data, std::size_t size, CanLinkInfo& out);

/// Asks the kernel about interface `name`. Never throws: a missing interface is exists = false,
/// a failed request sets `error`.
CanLinkInfo query_can_link(const std::string& name);

}  // namespace hesa

#include "apps/support/can_link.hpp"

#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace hesa {
namespace {

constexpr std::size_t kAlign = 4;  // NLMSG_ALIGNTO and RTA_ALIGNTO
constexpr std::size_t align(std::size_t n) noexcept { return (n + kAlign - 1) & ~(kAlign - 1); }
constexpr std::size_t kAttrHeader = align(sizeof(rtattr));

/// Calls f(type, payload, payload_size) for each attribute of [p, p + size).
template <typename F>
void for_each_attribute(const unsigned char* p, std::size_t size, F&& f) {
  while (size >= kAttrHeader) {
    rtattr a{};
    std::memcpy(&a, p, sizeof a);
    if (a.rta_len < kAttrHeader || a.rta_len > size) return;
    f(static_cast<unsigned>(a.rta_type & NLA_TYPE_MASK), p + kAttrHeader, a.rta_len - kAttrHeader);
    const std::size_t step = align(a.rta_len);
    if (step >= size) return;
    p += step;
    size -= step;
  }
}

void parse_can_data(const unsigned char* p, std::size_t size, CanLinkInfo& out) {
  for_each_attribute(p, size, [&](unsigned type, const unsigned char* v, std::size_t n) {
    if (type == IFLA_CAN_BITTIMING && n >= sizeof(can_bittiming)) {
      can_bittiming bt{};
      std::memcpy(&bt, v, sizeof bt);
      out.bitrate_bps = bt.bitrate;
    } else if (type == IFLA_CAN_STATE && n >= sizeof(std::uint32_t)) {
      std::memcpy(&out.state, v, sizeof out.state);
      out.has_state = true;
    }
  });
}

}  // namespace

const char* can_state_name(std::uint32_t state) noexcept {
  constexpr std::array<const char*, 6> kNames = {"error-active", "error-warning", "error-passive",
                                                 "bus-off",      "stopped",       "sleeping"};
  return state < kNames.size() ? kNames[state] : "unknown";
}

bool parse_can_link_message(const void* data, std::size_t size, CanLinkInfo& out) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  nlmsghdr h{};
  if (size < sizeof h) return false;
  std::memcpy(&h, bytes, sizeof h);
  const std::size_t header = align(sizeof(nlmsghdr));
  if (h.nlmsg_type != RTM_NEWLINK || h.nlmsg_len > size ||
      h.nlmsg_len < header + sizeof(ifinfomsg)) {
    return false;
  }
  ifinfomsg info{};
  std::memcpy(&info, bytes + header, sizeof info);
  out.exists = true;
  out.up = (info.ifi_flags & IFF_UP) != 0;
  const std::size_t attrs = header + align(sizeof(ifinfomsg));
  if (h.nlmsg_len <= attrs) return true;
  for_each_attribute(bytes + attrs, h.nlmsg_len - attrs,
                     [&](unsigned type, const unsigned char* v, std::size_t n) {
                       if (type != IFLA_LINKINFO) return;
                       for_each_attribute(
                           v, n, [&](unsigned t, const unsigned char* w, std::size_t m) {
                             if (t == IFLA_INFO_KIND) {
                               out.kind.assign(reinterpret_cast<const char*>(w),
                                               strnlen(reinterpret_cast<const char*>(w), m));
                             } else if (t == IFLA_INFO_DATA) {
                               parse_can_data(w, m, out);
                             }
                           });
                     });
  return true;
}

CanLinkInfo query_can_link(const std::string& name) {
  CanLinkInfo out;
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) {
    if (errno != ENODEV && errno != ENXIO)
      out.error = std::string("if_nametoindex: ") + std::strerror(errno);
    return out;
  }
  const int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) {
    out.error = std::string("netlink socket: ") + std::strerror(errno);
    return out;
  }
  struct Request {
    nlmsghdr header;
    ifinfomsg info;
  } request{};
  request.header.nlmsg_len = sizeof request;
  request.header.nlmsg_type = RTM_GETLINK;
  request.header.nlmsg_flags = NLM_F_REQUEST;
  request.header.nlmsg_seq = 1;
  request.info.ifi_family = AF_UNSPEC;
  request.info.ifi_index = static_cast<int>(index);
  std::array<unsigned char, 16384> answer{};
  if (send(fd, &request, sizeof request, 0) < 0) {
    out.error = std::string("netlink send: ") + std::strerror(errno);
  } else {
    const ssize_t n = recv(fd, answer.data(), answer.size(), 0);
    if (n < 0) {
      out.error = std::string("netlink recv: ") + std::strerror(errno);
    } else if (!parse_can_link_message(answer.data(), static_cast<std::size_t>(n), out)) {
      nlmsghdr h{};
      if (static_cast<std::size_t>(n) >= sizeof h) std::memcpy(&h, answer.data(), sizeof h);
      if (h.nlmsg_type == NLMSG_ERROR &&
          static_cast<std::size_t>(n) >= sizeof h + sizeof(nlmsgerr)) {
        nlmsgerr e{};
        std::memcpy(&e, answer.data() + align(sizeof h), sizeof e);
        if (e.error != -ENODEV) {  // ENODEV: gone between the two calls (exists stays false)
          out.error = std::string("RTM_GETLINK: ") + std::strerror(-e.error);
        }
      } else {
        out.error = "RTM_GETLINK: no link message in the answer";
      }
    }
  }
  close(fd);
  return out;
}

}  // namespace hesa

// The CAN link reader: an RTM_NEWLINK message written out by hand in the kernel's layout
// (linux/rtnetlink.h, linux/if_link.h, linux/can/netlink.h) parses to its kind, bitrate and
// state; a truncated one is refused or ends the walk; the kernel answers for real interfaces.
#include <gtest/gtest.h>
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "apps/support/can_link.hpp"

namespace hesa {
namespace {

std::size_t align4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

/// Appends one attribute (header, payload, padding) and returns its offset.
std::size_t put_attribute(std::vector<unsigned char>& m, unsigned short type, const void* payload,
                          std::size_t size) {
  const std::size_t at = m.size();
  rtattr a{};
  a.rta_type = type;
  a.rta_len = static_cast<unsigned short>(sizeof(rtattr) + size);
  m.resize(at + align4(a.rta_len));
  std::memcpy(m.data() + at, &a, sizeof a);
  if (size > 0) std::memcpy(m.data() + at + sizeof a, payload, size);
  return at;
}

/// Sets the length of the attribute at `at` to reach the end of `m` (a nest).
void close_nest(std::vector<unsigned char>& m, std::size_t at) {
  rtattr a{};
  std::memcpy(&a, m.data() + at, sizeof a);
  a.rta_len = static_cast<unsigned short>(m.size() - at);
  std::memcpy(m.data() + at, &a, sizeof a);
}

/// RTM_NEWLINK for a CAN controller: `flags`, kind `kind`, bitrate, state.
std::vector<unsigned char> link_message(unsigned flags, const char* kind, std::uint32_t bitrate,
                                        std::uint32_t state) {
  std::vector<unsigned char> m(NLMSG_ALIGN(sizeof(nlmsghdr)) + NLMSG_ALIGN(sizeof(ifinfomsg)));
  ifinfomsg info{};
  info.ifi_family = AF_UNSPEC;
  info.ifi_index = 7;
  info.ifi_flags = flags;
  std::memcpy(m.data() + NLMSG_ALIGN(sizeof(nlmsghdr)), &info, sizeof info);
  put_attribute(m, IFLA_IFNAME, "can0", 5);
  const std::size_t linkinfo = put_attribute(m, IFLA_LINKINFO, nullptr, 0);
  put_attribute(m, IFLA_INFO_KIND, kind, std::strlen(kind) + 1);
  const std::size_t data = put_attribute(m, IFLA_INFO_DATA | NLA_F_NESTED, nullptr, 0);
  can_bittiming bt{};
  bt.bitrate = bitrate;
  bt.sample_point = 875;
  put_attribute(m, IFLA_CAN_BITTIMING, &bt, sizeof bt);
  put_attribute(m, IFLA_CAN_STATE, &state, sizeof state);
  close_nest(m, data);
  close_nest(m, linkinfo);
  nlmsghdr h{};
  h.nlmsg_len = static_cast<std::uint32_t>(m.size());
  h.nlmsg_type = RTM_NEWLINK;
  std::memcpy(m.data(), &h, sizeof h);
  return m;
}

TEST(CanLink, ParsesKindBitrateAndStateOfACanController) {
  const auto m = link_message(IFF_UP | IFF_RUNNING, "can", 500'000, CAN_STATE_BUS_OFF);
  CanLinkInfo info;
  ASSERT_TRUE(parse_can_link_message(m.data(), m.size(), info));
  EXPECT_TRUE(info.exists);
  EXPECT_TRUE(info.up);
  EXPECT_EQ(info.kind, "can");
  EXPECT_EQ(info.bitrate_bps, 500'000u);
  ASSERT_TRUE(info.has_state);
  EXPECT_EQ(info.state, kCanStateBusOff);
  EXPECT_STREQ(can_state_name(info.state), "bus-off");
}

TEST(CanLink, DownInterfaceIsNotUp) {
  const auto m = link_message(0, "can", 1'000'000, CAN_STATE_STOPPED);
  CanLinkInfo info;
  ASSERT_TRUE(parse_can_link_message(m.data(), m.size(), info));
  EXPECT_FALSE(info.up);
  EXPECT_EQ(info.state, kCanStateStopped);
}

TEST(CanLink, StateNumbersAreTheKernels) {
  EXPECT_EQ(kCanStateErrorActive, static_cast<std::uint32_t>(CAN_STATE_ERROR_ACTIVE));
  EXPECT_EQ(kCanStateErrorWarning, static_cast<std::uint32_t>(CAN_STATE_ERROR_WARNING));
  EXPECT_EQ(kCanStateErrorPassive, static_cast<std::uint32_t>(CAN_STATE_ERROR_PASSIVE));
  EXPECT_EQ(kCanStateBusOff, static_cast<std::uint32_t>(CAN_STATE_BUS_OFF));
  EXPECT_EQ(kCanStateStopped, static_cast<std::uint32_t>(CAN_STATE_STOPPED));
  EXPECT_EQ(kCanStateSleeping, static_cast<std::uint32_t>(CAN_STATE_SLEEPING));
  EXPECT_STREQ(can_state_name(99), "unknown");
}

TEST(CanLink, TruncatedMessagesAreRefusedOrStopTheWalk) {
  const auto m = link_message(IFF_UP, "can", 1'000'000, CAN_STATE_ERROR_ACTIVE);
  CanLinkInfo info;
  EXPECT_FALSE(parse_can_link_message(m.data(), 8, info));             // half a header
  EXPECT_FALSE(parse_can_link_message(m.data(), m.size() - 4, info));  // shorter than nlmsg_len
  // A message whose own length ends inside the link info: the walk stops, nothing is made up.
  auto cut = m;
  nlmsghdr h{};
  std::memcpy(&h, cut.data(), sizeof h);
  h.nlmsg_len = static_cast<std::uint32_t>(NLMSG_ALIGN(sizeof(nlmsghdr)) +
                                           NLMSG_ALIGN(sizeof(ifinfomsg)) + 12);
  std::memcpy(cut.data(), &h, sizeof h);
  CanLinkInfo partial;
  ASSERT_TRUE(parse_can_link_message(cut.data(), cut.size(), partial));
  EXPECT_TRUE(partial.up);
  EXPECT_EQ(partial.kind, "");
  EXPECT_EQ(partial.bitrate_bps, 0u);
  EXPECT_FALSE(partial.has_state);
}

TEST(CanLink, TheKernelAnswersForLoopbackAndNotForAMissingInterface) {
  const CanLinkInfo lo = query_can_link("lo");
  EXPECT_EQ(lo.error, "");
  EXPECT_TRUE(lo.exists);
  EXPECT_EQ(lo.kind, "");  // not a CAN link: no link info kind
  EXPECT_EQ(lo.bitrate_bps, 0u);
  const CanLinkInfo missing = query_can_link("hesamissing0");
  EXPECT_EQ(missing.error, "");
  EXPECT_FALSE(missing.exists);
}

}  // namespace
}  // namespace hesa

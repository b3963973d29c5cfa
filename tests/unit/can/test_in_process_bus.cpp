#include <gtest/gtest.h>

#include "drivers/can/in_process_bus.hpp"

namespace hesa::can {
namespace {

TEST(InProcessBus, DeliversToOthersNotToSelfUnlessAsked) {
  InProcessBus wire;
  auto& a = wire.add_endpoint();
  auto& b = wire.add_endpoint();
  wire.set_time_ns(42);
  ASSERT_EQ(a.send(CanFrame::make(0x123, {1, 2})), TxResult::kOk);
  CanFrame f;
  ASSERT_TRUE(b.receive(f, 0));
  EXPECT_EQ(f, CanFrame::make(0x123, {1, 2}));
  EXPECT_EQ(f.stamp_ns, 42);
  EXPECT_FALSE(a.receive(f, 0));
  a.set_receive_own(true);
  a.send(CanFrame::make(0x124, {}));
  EXPECT_TRUE(a.receive(f, 0));
  EXPECT_EQ(f.id, 0x124u);
}

TEST(InProcessBus, FiltersByIdAndMask) {
  InProcessBus wire;
  auto& a = wire.add_endpoint();
  auto& b = wire.add_endpoint();
  const CanFilter filters[] = {{0x180, 0x780}, {0x701, 0x7FF}};  // all TPDO1s, heartbeat of node 1
  b.set_filters(filters, 2);
  for (std::uint32_t id : {0x181u, 0x1FFu, 0x701u, 0x702u, 0x281u}) a.send(CanFrame::make(id, {0}));
  CanFrame f;
  std::vector<std::uint32_t> got;
  while (b.receive(f, 0)) got.push_back(f.id);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0x181, 0x1FF, 0x701}));
}

TEST(InProcessBus, QueueFullIsReportedWithoutBlockingAndOverflowIsCounted) {
  InProcessBus wire(4);
  auto& a = wire.add_endpoint();
  auto& b = wire.add_endpoint();
  a.set_tx_queue_full(true);
  EXPECT_EQ(a.send(CanFrame::make(1, {})), TxResult::kQueueFull);
  EXPECT_EQ(a.counters().tx_queue_full, 1u);
  a.set_tx_queue_full(false);
  for (int i = 0; i < 6; ++i) a.send(CanFrame::make(1, {}));
  EXPECT_EQ(b.pending(), 4u);
  EXPECT_EQ(b.counters().rx_dropped, 2u);
}

TEST(InProcessBus, S28_ErrorFramesBecomeBusState) {
  InProcessBus wire;
  auto& a = wire.add_endpoint();
  CanFrame f;
  wire.inject_error(make_error_frame(kErrController, kErrCtrlTxWarning));
  EXPECT_FALSE(a.receive(f, 0)) << "error frames are absorbed, not returned";
  EXPECT_EQ(a.state(), BusState::kWarning);
  wire.inject_error(make_error_frame(kErrController, kErrCtrlRxPassive));
  a.receive(f, 0);
  EXPECT_EQ(a.state(), BusState::kPassive);
  wire.inject_error(make_error_frame(kErrBusOff));
  a.receive(f, 0);
  EXPECT_EQ(a.state(), BusState::kBusOff);
  EXPECT_EQ(a.send(CanFrame::make(1, {})), TxResult::kError) << "no transmit while bus-off";
  wire.inject_error(make_error_frame(kErrController, kErrCtrlActive));
  a.receive(f, 0);
  EXPECT_EQ(a.state(), BusState::kBusOff) << "only a restart leaves bus-off";
  wire.inject_error(make_error_frame(kErrRestarted));
  a.receive(f, 0);
  EXPECT_EQ(a.state(), BusState::kRestarted);
  EXPECT_EQ(a.counters().rx_error_frames, 5u);
  EXPECT_EQ(a.counters().bus_off_events, 1u);
  EXPECT_EQ(next_bus_state(BusState::kRestarted, CanFrame::make(1, {})), BusState::kActive);
}

}  // namespace
}  // namespace hesa::can

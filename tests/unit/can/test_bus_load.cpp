// The bus-load model checked against the traffic the actuators really put on a bus.
#include <gtest/gtest.h>

#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "drivers/can/bus_load.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/cia402_emulator.hpp"
#include "tests/unit/can/rig.hpp"

namespace hesa::can {
namespace {

TEST(BusLoad, FrameBitLengths) {
  // 8-byte standard frame: 111 bits without stuffing, 135 worst case (the textbook figures).
  EXPECT_EQ(frame_bits(8, false, false), 111u);
  EXPECT_EQ(frame_bits(8, false, true), 135u);
  EXPECT_EQ(frame_bits(4, false, true), 95u);
  EXPECT_EQ(frame_bits(1, false, true), 65u);
  EXPECT_EQ(frame_bits(0, false, true), 55u);
  EXPECT_EQ(frame_bits(8, true, false), 131u);
  EXPECT_EQ(frame_bits(8, true, true), 160u);
}

/// Counts everything on the wire in the ticks after start-up.
struct Tap {
  InProcessEndpoint& ep;
  BusLoadMeter meter;
  void drain() {
    CanFrame f;
    while (ep.receive(f, 0)) meter.add(f);
  }
};

TEST(BusLoad, AkModelMatchesTwoDrivesAtOneKilohertz) {
  test::Rig r;
  Tap tap{r.wire.add_endpoint(), {}};
  AkModelTable table;
  AkMitEmulatorConfig c1, c2;
  c1.motor_id = 1;
  c2.motor_id = 2;
  AkMitEmulator e1(r.drives, c1), e2(r.drives, c2);
  AkMitDriveConfig d1, d2;
  d1.motor_id = 1;
  d2.motor_id = 2;
  AkMitActuator a1(r.host, d1, table[AkModel::kAk80_9], {}, {12.0, 0.02});
  AkMitActuator a2(r.host, d2, table[AkModel::kAk80_9], {}, {12.0, 0.02});
  r.actuators.attach(Side::kLeft, &a1);
  r.actuators.attach(Side::kRight, &a2);
  r.step_drives = [&](std::int64_t t) {
    CanFrame f;
    while (r.drives.receive(f, 0)) {
      e1.handle(f, t);
      e2.handle(f, t);
    }
  };
  r.actuators.enable_all(r.now_ns);
  r.run(10);
  tap.drain();
  tap.meter = {};
  for (int i = 0; i < 1000; ++i) {
    r.tick();
    tap.drain();
  }
  EXPECT_EQ(tap.ep.counters().rx_dropped, 0u);
  const BusLoadEstimate model = ak_mit_load(2, 1000.0);
  EXPECT_EQ(static_cast<double>(tap.meter.frames()), model.frames_per_s);
  EXPECT_EQ(static_cast<double>(tap.meter.bits_worst()), model.bits_per_s_worst);
  EXPECT_NEAR(tap.meter.share_worst(1.0, 1e6), 0.54, 1e-12);
}

TEST(BusLoad, Cia402ModelMatchesTwoDrivesAtOneKilohertz) {
  test::Rig r;
  Tap tap{r.wire.add_endpoint(), {}};
  Cia402EmulatorConfig c1, c2;
  c1.node_id = 1;
  c2.node_id = 2;
  Cia402Emulator e1(r.drives, c1), e2(r.drives, c2);
  Cia402DriveConfig d1, d2;
  d1.node_id = 1;
  d2.node_id = 2;
  Cia402Actuator a1(r.host, d1, {}, {12.0, 0.02});
  Cia402Actuator a2(r.host, d2, {}, {12.0, 0.02});
  CanopenMaster master(r.host, 127, 10);
  r.actuators.attach(Side::kLeft, &a1);
  r.actuators.attach(Side::kRight, &a2);
  r.actuators.set_canopen_master(&master);
  r.step_drives = [&](std::int64_t t) {
    CanFrame f;
    while (r.drives.receive(f, 0)) {
      e1.handle(f, t);
      e2.handle(f, t);
    }
    e1.advance(t);
    e2.advance(t);
  };
  r.actuators.enable_all(r.now_ns);
  ASSERT_GT(r.run_until([&] {
    return a1.status().state == ActuatorState::kEnabled && a2.status().state == ActuatorState::kEnabled;
  }, 300), 0);
  r.run(5);
  tap.drain();
  tap.meter = {};
  for (int i = 0; i < 1000; ++i) {
    r.tick();
    tap.drain();
  }
  EXPECT_EQ(tap.ep.counters().rx_dropped, 0u);
  const BusLoadEstimate model = cia402_load(2, 1000.0, 10.0);
  EXPECT_EQ(static_cast<double>(tap.meter.frames()), model.frames_per_s);
  EXPECT_EQ(static_cast<double>(tap.meter.bits_worst()), model.bits_per_s_worst);
}

}  // namespace
}  // namespace hesa::can

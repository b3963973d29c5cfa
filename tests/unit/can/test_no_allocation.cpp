// The tick path of the CAN side allocates nothing: poll, feedback and command of both actuator
// kinds over the in-process bus, counted with the replaced global operator new of
// tests/support/allocation_counter.hpp.
#include <cmath>

#include <gtest/gtest.h>

#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/cia402_emulator.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/unit/can/rig.hpp"

namespace hesa::can {
namespace {

TEST(CanTickPath, AllocatesNothingAcrossManyTicks) {
  test::Rig r;
  AkModelTable table;
  AkMitEmulatorConfig ec;
  ec.motor_id = 1;
  ec.reply_can_id = 0x0F0;
  AkMitEmulator ak_emu(r.drives, ec);
  Cia402EmulatorConfig cc;
  cc.node_id = 2;
  Cia402Emulator co_emu(r.drives, cc);
  AkMitDriveConfig ad;
  ad.motor_id = 1;
  ad.reply_can_id = 0x0F0;
  Cia402DriveConfig cd;
  cd.node_id = 2;
  AkMitActuator right(r.host, ad, table[AkModel::kAk80_9], {}, {12.0, 0.02});
  Cia402Actuator left(r.host, cd, {}, {12.0, 0.02});
  CanopenMaster master(r.host, 127, 10);
  r.actuators.attach(Side::kRight, &right);
  r.actuators.attach(Side::kLeft, &left);
  r.actuators.set_canopen_master(&master);
  r.step_drives = [&](std::int64_t t) {
    CanFrame f;
    while (r.drives.receive(f, 0)) {
      ak_emu.handle(f, t);
      co_emu.handle(f, t);
    }
    co_emu.advance(t);
  };
  r.actuators.enable_all(r.now_ns);
  ASSERT_GT(r.run_until([&] {
    return right.status().state == ActuatorState::kEnabled &&
           left.status().state == ActuatorState::kEnabled;
  }, 300), 0);
  const hesa::test::AllocationCounter allocations;
  for (int i = 0; i < 5000; ++i) {
    r.torque_nm = {std::sin(i * 0.01) * 3.0, -std::sin(i * 0.01) * 3.0};
    r.tick();
  }
  co_emu.inject_fault(0x2310);  // the fault path too
  r.run(50);
  EXPECT_EQ(allocations.count(), 0u);
  const hesa::test::AllocationCounter diagnostic_allocations;
  EXPECT_FALSE(right.diagnostic().empty());  // not rt-safe: it allocates, which the counter sees
  EXPECT_GT(diagnostic_allocations.count(), 0u) << "the allocation counter is not counting";
  EXPECT_EQ(left.status().state, ActuatorState::kFault);
  EXPECT_EQ(right.status().state, ActuatorState::kEnabled);
}

}  // namespace
}  // namespace hesa::can

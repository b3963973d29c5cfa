// Arbitrary frames into every decoder and into both actuators (S29): nothing crashes, a rejected
// frame leaves the decoded output untouched, and feedback is always finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_codec.hpp"
#include "drivers/can/canopen.hpp"
#include "drivers/can/cia402.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/in_process_bus.hpp"

using namespace hesa::can;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
bool finite(const hesa::ActuatorFeedback& f) {
  return std::isfinite(f.position_rad) && std::isfinite(f.velocity_rad_s) &&
         std::isfinite(f.torque_nm) && std::isfinite(f.temperature_c);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  InProcessBus wire(64);
  InProcessEndpoint& host = wire.add_endpoint();
  AkModelTable table;
  AkMitDriveConfig ad;
  ad.motor_id = 1;
  Cia402DriveConfig cd;
  cd.node_id = 2;
  AkMitActuator ak(host, ad, table[AkModel::kAk80_9], {}, {12.0, 0.02});
  Cia402Actuator co(host, cd, {}, {12.0, 0.02});
  ActuatorBus bus(host);
  bus.attach(hesa::Side::kRight, &ak);
  bus.attach(hesa::Side::kLeft, &co);
  bus.enable_all(0);
  std::int64_t now = 0;
  std::size_t i = 0;
  while (i + 3 <= size) {  // 2 bytes id+flags, 1 byte length, then the data
    CanFrame f;
    f.id = (static_cast<std::uint32_t>(data[i]) << 8 | data[i + 1]) & 0x7FFu;
    f.remote = (data[i] & 0x80) != 0;
    f.error = (data[i] & 0x40) != 0;
    f.extended = (data[i] & 0x20) != 0;
    f.length = static_cast<std::uint8_t>(data[i + 2] % 9);
    i += 3;
    for (std::size_t k = 0; k < f.length && i < size; ++k) f.data[k] = data[i++];

    MitReply r;
    r.position_rad = 99.0;
    if (decode_mit_reply(f, {0, 1}, AkMitRanges{}, r) != Reject::kNone) check(r.position_rad == 99.0);
    else check(r.motor_id == 1 && std::fabs(r.position_rad) <= 12.5 && r.error_code <= 6);
    MitCommand c;
    (void)decode_mit_command(f, AkMitRanges{}, c);
    canopen::Sdo s;
    s.index = 0xBEEF;
    if (canopen::decode_sdo_response(f, 2, s) != Reject::kNone) check(s.index == 0xBEEF);
    (void)canopen::decode_sdo_request(f, 2, s);
    canopen::Emergency e;
    (void)canopen::decode_emcy(f, 2, e);
    canopen::NmtState st{};
    (void)canopen::decode_heartbeat(f, 2, st);
    canopen::NmtCommand nc{};
    std::uint8_t node = 0;
    (void)canopen::decode_nmt(f, nc, node);
    cia402::StatusPdo sp;
    (void)cia402::decode_status_pdo(f, 2, sp);
    cia402::MotionPdo mp;
    (void)cia402::decode_motion_pdo(f, 2, mp);
    (void)next_bus_state(hesa::BusState::kActive, f);

    now += 1'000'000;
    bus.dispatch(f, now);
    std::array<hesa::ActuatorFeedback, hesa::kSideCount> fb{};
    bus.feedback(fb, now);
    check(finite(fb[0]) && finite(fb[1]));
    bus.command({std::nan(""), 1e9}, now);
    // The host never sends a non-finite or unbounded torque, whatever came in.
    check(std::fabs(ak.status().last_motor_torque_command_nm) <= 12.0 + 1e-9);
    check(std::fabs(co.status().last_motor_torque_command_nm) <= 12.0 + 1e-9);
    CanFrame out;
    while (host.receive(out, 0)) {
    }
  }
  return 0;
}

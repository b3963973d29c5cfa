// CAN codecs: encode + decode cost per frame; bus load of two drives at 1 kHz (printed as
// context before the timings: the model and the traffic measured on the in-process bus).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_codec.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "drivers/can/bus_load.hpp"
#include "drivers/can/canopen.hpp"
#include "drivers/can/cia402.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/cia402_emulator.hpp"
#include "drivers/can/in_process_bus.hpp"

namespace hesa::can {
namespace {

const AkMitRanges kRanges{};

void BM_AkMitCommandEncode(benchmark::State& state) {
  MitCommand c;
  double t = 0.0;
  for (auto _ : state) {
    c.torque_nm = t;
    t = t > 17.0 ? -17.0 : t + 0.01;
    CanFrame f = encode_mit_command(1, c, kRanges);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_AkMitCommandEncode);

void BM_AkMitReplyDecode(benchmark::State& state) {
  CanFrame f = CanFrame::make(0x000, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00, 0x28, 0x00});
  MitReply r;
  std::uint8_t k = 0;
  for (auto _ : state) {
    f.data[2] = k++;
    const Reject why = decode_mit_reply(f, {0x000, 1}, kRanges, r);
    benchmark::DoNotOptimize(why);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AkMitReplyDecode);

void BM_AkMitEncodeDecodePair(benchmark::State& state) {  // one command + one reply per tick
  MitCommand c;
  MitReply m;
  m.motor_id = 1;
  double t = 0.0;
  for (auto _ : state) {
    c.torque_nm = t;
    m.torque_nm = t;
    t = t > 17.0 ? -17.0 : t + 0.01;
    CanFrame cmd = encode_mit_command(1, c, kRanges);
    benchmark::DoNotOptimize(cmd);
    MitReply back;
    const Reject why = decode_mit_reply(encode_mit_reply(0, m, kRanges), {0, 1}, kRanges, back);
    benchmark::DoNotOptimize(why);
    benchmark::DoNotOptimize(back);
  }
}
BENCHMARK(BM_AkMitEncodeDecodePair);

void BM_Cia402CommandPdoEncode(benchmark::State& state) {
  std::int16_t pm = 0;
  for (auto _ : state) {
    const std::int16_t t = cia402::torque_to_permille(pm * 0.001, 2.5, 4800);
    CanFrame f = cia402::encode_command_pdo(1, {0x000F, t});
    benchmark::DoNotOptimize(f);
    pm = static_cast<std::int16_t>(pm > 4000 ? -4000 : pm + 1);
  }
}
BENCHMARK(BM_Cia402CommandPdoEncode);

void BM_Cia402FeedbackPdosDecode(benchmark::State& state) {  // TPDO1 + TPDO2
  CanFrame s = cia402::encode_status_pdo(1, {0x0237, 400});
  CanFrame m = cia402::encode_motion_pdo(1, {100000, -2000});
  std::uint8_t k = 0;
  for (auto _ : state) {
    m.data[0] = k++;
    cia402::StatusPdo sp;
    cia402::MotionPdo mp;
    const Reject a = cia402::decode_status_pdo(s, 1, sp);
    const Reject b = cia402::decode_motion_pdo(m, 1, mp);
    const cia402::DriveState st = cia402::decode_statusword(sp.statusword);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(mp);
  }
}
BENCHMARK(BM_Cia402FeedbackPdosDecode);

void BM_CanopenSdoEncodeDecode(benchmark::State& state) {
  std::uint32_t v = 0;
  for (auto _ : state) {
    const CanFrame f =
        canopen::encode_sdo_response(1, {canopen::SdoKind::kUploadResponse, 0x6076, 0, 4, v++});
    canopen::Sdo s;
    const Reject why = canopen::decode_sdo_response(f, 1, s);
    benchmark::DoNotOptimize(why);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CanopenSdoEncodeDecode);

void BM_CanopenEmcyHeartbeatDecode(benchmark::State& state) {
  const CanFrame e = CanFrame::make(0x081, {0x10, 0x23, 0x01, 0, 0, 0, 0, 0});
  const CanFrame h = CanFrame::make(0x701, {0x05});
  for (auto _ : state) {
    canopen::Emergency em;
    canopen::NmtState ns{};
    const Reject a = canopen::decode_emcy(e, 1, em);
    const Reject b = canopen::decode_heartbeat(h, 1, ns);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(em);
  }
}
BENCHMARK(BM_CanopenEmcyHeartbeatDecode);

// ---- bus load -----------------------------------------------------------------------------------
/// Host, drives and a tap (which sees every frame) on one in-process bus; 1 kHz ticks.
struct LoadRig {
  InProcessBus wire;
  InProcessEndpoint& host = wire.add_endpoint();
  InProcessEndpoint& drives = wire.add_endpoint();
  InProcessEndpoint& tap = wire.add_endpoint();
  ActuatorBus bus{host};
  BusLoadMeter meter;
  std::array<ActuatorFeedback, kSideCount> feedback{};
  std::int64_t now_ns = 0;

  template <typename StepDrives>
  bool run(StepDrives step_drives) {
    bus.enable_all(now_ns);
    auto tick = [&](bool count) {
      now_ns += 1'000'000;
      wire.set_time_ns(now_ns);
      bus.poll(now_ns);
      bus.feedback(feedback, now_ns);
      bus.command({1.0, -1.0}, now_ns);
      step_drives(now_ns);
      CanFrame f;
      while (tap.receive(f, 0)) {
        if (count) meter.add(f);
      }
    };
    for (int i = 0; i < 300; ++i) tick(false);  // start-up
    const bool enabled = feedback[0].enabled && feedback[1].enabled;
    for (int i = 0; i < 1000; ++i) tick(true);  // exactly 1 s of simulated time
    return enabled;
  }
};

void print(const char* name, const BusLoadEstimate& model, const BusLoadMeter& m, bool enabled) {
  std::printf(
      "bus load, %s, 2 drives at 1 kHz:\n  model    %.0f frames/s, %.2f %% (no stuffing) / "
      "%.2f %% (worst-case stuffing) of 1 Mbit/s\n  measured %llu frames/s, %.2f %% / %.2f %% "
      "(traffic of the actuators and emulators on the in-process bus, drives %s)\n",
      name, model.frames_per_s, model.bits_per_s_nominal / 1e4, model.bits_per_s_worst / 1e4,
      static_cast<unsigned long long>(m.frames()), 100.0 * m.share_nominal(1.0, 1e6),
      100.0 * m.share_worst(1.0, 1e6), enabled ? "enabled" : "NOT ENABLED");
}

void report_bus_load() {
  const ActuatorLimits limits{12.0, 0.02};
  {
    LoadRig r;
    AkModelTable table;
    AkMitDriveConfig d1, d2;
    d1.motor_id = 1;
    d2.motor_id = 2;
    AkMitEmulatorConfig e1, e2;
    e1.motor_id = 1;
    e2.motor_id = 2;
    AkMitActuator a1(r.host, d1, table[AkModel::kAk80_9], {}, limits);
    AkMitActuator a2(r.host, d2, table[AkModel::kAk80_9], {}, limits);
    AkMitEmulator m1(r.drives, e1), m2(r.drives, e2);
    r.bus.attach(Side::kLeft, &a1);
    r.bus.attach(Side::kRight, &a2);
    const bool ok = r.run([&](std::int64_t t) {
      CanFrame f;
      while (r.drives.receive(f, 0)) {
        m1.handle(f, t);
        m2.handle(f, t);
      }
    });
    print("AK MIT mode (command + reply per drive)", ak_mit_load(2, 1000.0), r.meter, ok);
  }
  {
    LoadRig r;
    Cia402DriveConfig d1, d2;
    d1.node_id = 1;
    d2.node_id = 2;
    Cia402EmulatorConfig e1, e2;
    e1.node_id = 1;
    e2.node_id = 2;
    Cia402Actuator a1(r.host, d1, {}, limits);
    Cia402Actuator a2(r.host, d2, {}, limits);
    Cia402Emulator m1(r.drives, e1), m2(r.drives, e2);
    CanopenMaster master(r.host, 127, 10);
    r.bus.attach(Side::kLeft, &a1);
    r.bus.attach(Side::kRight, &a2);
    r.bus.set_canopen_master(&master);
    const bool ok = r.run([&](std::int64_t t) {
      CanFrame f;
      while (r.drives.receive(f, 0)) {
        m1.handle(f, t);
        m2.handle(f, t);
      }
      m1.advance(t);
      m2.advance(t);
    });
    print("CiA 402 CST (SYNC + RPDO1 + TPDO1 + TPDO2, heartbeats 10 ms)",
          cia402_load(2, 1000.0, 10.0), r.meter, ok);
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace hesa::can

int main(int argc, char** argv) {
  hesa::can::report_bus_load();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

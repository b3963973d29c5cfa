// hesa actuators check: brings each drive up with zero torque and reports id, protocol, state,
// position, temperature, error code and round-trip time; exits 1 with a plain message when a
// drive is missing or faulty. Drives come from the device file (--config: its `actuators` and
// `safety` sections) or from --drive; --emulate runs the same sequence against the drive
// emulators on an in-process bus (implied when the file's drives are `simulated`).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_checks.hpp"
#include "apps/command.hpp"
#include "apps/support/hesa_config.hpp"
#include "common/units.hpp"
#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/actuator_config.hpp"
#include "drivers/can/ak_mit_actuator.hpp"
#include "drivers/can/ak_mit_emulator.hpp"
#include "drivers/can/cia402_actuator.hpp"
#include "drivers/can/cia402_emulator.hpp"
#include "drivers/can/in_process_bus.hpp"
#include "drivers/can/socketcan_bus.hpp"

namespace hesa::app {
namespace {

using namespace hesa::can;

struct CheckOptions {
  std::string config_path;
  std::string interface = "can0";
  bool interface_given = false;
  std::vector<std::string> drives;
  std::int64_t reply_can_id = 0;
  double torque_max_nm = 0.0;
  double feedback_timeout_s = 0.05;
  double timeout_s = 2.0;
  bool emulate = false;
  std::vector<std::string> emulate_missing;
  std::vector<std::string> emulate_fault;
};

struct DriveSpec {
  Side side = Side::kLeft;
  can::ActuatorConfig config;
};

/// SIDE:PROTOCOL:ID[:MODEL], e.g. right:ak_mit:1:ak80_9 or left:cia402:3.
DriveSpec parse_drive(const std::string& text, std::int64_t reply_can_id) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  const std::string usage = "--drive '" + text +
                            "': expected SIDE:PROTOCOL:ID[:MODEL], e.g. right:ak_mit:1:ak80_9 "
                            "or left:cia402:3";
  if (parts.size() < 3 || parts.size() > 4) throw std::invalid_argument(usage);
  DriveSpec d;
  if (parts[0] == "left") {
    d.side = Side::kLeft;
  } else if (parts[0] == "right") {
    d.side = Side::kRight;
  } else {
    throw std::invalid_argument(usage + " (SIDE is left or right)");
  }
  long id = 0;
  try {
    std::size_t used = 0;
    id = std::stol(parts[2], &used, 0);
    if (used != parts[2].size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument(usage + " (ID '" + parts[2] + "' is not a number)");
  }
  if (id < 1 || id > 127) throw std::invalid_argument(usage + " (ID must be 1..127)");
  if (parts[1] == "ak_mit") {
    d.config.protocol = Protocol::kAkMit;
    d.config.ak_mit.motor_id = id;
    d.config.ak_mit.reply_can_id = reply_can_id;
    const std::string model = parts.size() == 4 ? parts[3] : "ak80_9";
    bool found = false;
    for (std::size_t i = 0; i < kAkModelCount; ++i) {
      if (kAkModelKeys[i] == model) {
        d.config.ak_mit.model = static_cast<AkModel>(i);
        found = true;
      }
    }
    if (!found)
      throw std::invalid_argument(usage + " (MODEL is ak80_9, ak60_6, ak70_10 or ak10_9)");
  } else if (parts[1] == "cia402") {
    if (parts.size() == 4) throw std::invalid_argument(usage + " (cia402 takes no MODEL)");
    d.config.protocol = Protocol::kCia402;
    d.config.cia402.node_id = id;
  } else {
    throw std::invalid_argument(usage + " (PROTOCOL is ak_mit or cia402)");
  }
  return d;
}

bool listed(const std::vector<std::string>& sides, Side s) {
  for (const auto& x : sides) {
    if (x == side_name(s)) return true;
  }
  return false;
}

/// The device file's drive entry (apps/support/hesa_config.hpp) in drivers/can terms.
DriveSpec from_device_file(Side side, const hesa::ActuatorConfig& a) {
  DriveSpec d;
  d.side = side;
  d.config.transmission.gear_ratio = a.gear_ratio;
  d.config.transmission.inverted = a.direction < 0;
  // File: hip = direction·(drive − zero)/ratio; here: hip = direction·drive/ratio − offset.
  d.config.transmission.zero_offset_rad =
      static_cast<double>(a.direction) * a.zero_offset_deg * kRadPerDeg / a.gear_ratio;
  if (a.protocol == hesa::ActuatorProtocol::kCia402) {
    d.config.protocol = Protocol::kCia402;
    d.config.cia402.node_id = a.can_node_id;
  } else {
    d.config.protocol = Protocol::kAkMit;
    d.config.ak_mit.motor_id = a.can_node_id;
    d.config.ak_mit.model = a.model;
  }
  return d;
}

int run_check(CheckOptions o) {
  std::vector<DriveSpec> specs;
  if (!o.config_path.empty()) {
    if (!o.drives.empty()) {
      throw std::invalid_argument("give either --config or --drive, not both");
    }
    const HesaConfig file = load_hesa_config(o.config_path);
    if (!file.actuators_present) {
      throw std::invalid_argument(o.config_path + ": no `actuators` section: no drive to check");
    }
    o.torque_max_nm = file.safety.torque_max_nm;
    o.feedback_timeout_s = file.safety.stream_timeout_s;
    if (!o.interface_given) o.interface = file.actuators.can_interface;
    int simulated = 0;
    int real = 0;
    for (std::size_t i = 0; i < kSideCount; ++i) {
      const hesa::ActuatorConfig& a = file.actuators.hip[i];
      if (!a.present) continue;
      (a.protocol == hesa::ActuatorProtocol::kSimulated ? simulated : real) += 1;
      specs.push_back(from_device_file(static_cast<Side>(i), a));
    }
    if (simulated > 0 && real > 0) {
      throw std::invalid_argument(o.config_path +
                                  ": actuators mixes `simulated` and real drives; check them "
                                  "with one kind at a time");
    }
    if (simulated > 0) o.emulate = true;
    for (auto& s : specs) s.config.ak_mit.reply_can_id = o.reply_can_id;
  } else if (!(o.torque_max_nm > 0.0)) {
    std::fprintf(stderr,
                 "hesa actuators check: --torque-max-nm is required with --drive (the "
                 "S1 limit; it is also written to the CiA 402 drive's 0x6072)\n");
    return kExitUsage;
  }
  if (o.drives.empty() && specs.empty()) {
    std::fprintf(stderr, "hesa actuators check: no --drive given; nothing to check\n");
    return kExitUsage;
  }
  for (const auto& t : o.drives) specs.push_back(parse_drive(t, o.reply_can_id));
  for (auto& s : specs) {
    s.config.ak_mit.startup_timeout_s = o.timeout_s;  // the drive's own start-up timeout is
    s.config.cia402.startup_timeout_s = o.timeout_s;  // the check's
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    for (std::size_t j = i + 1; j < specs.size(); ++j) {
      if (specs[i].side == specs[j].side) {
        throw std::invalid_argument(std::string("two --drive entries for side ") +
                                    std::string(side_name(specs[i].side)));
      }
    }
  }
  const ActuatorLimits limits{o.torque_max_nm, o.feedback_timeout_s};
  AkModelTable table;

  // Transport: the kernel's, or an in-process bus with emulators on a second endpoint.
  std::unique_ptr<SocketCanBus> socket_bus;
  InProcessBus wire;
  InProcessEndpoint* host_ep = nullptr;
  InProcessEndpoint* drive_ep = nullptr;
  CanBus* bus = nullptr;
  if (o.emulate) {
    host_ep = &wire.add_endpoint();
    drive_ep = &wire.add_endpoint();
    bus = host_ep;
  } else {
    SocketCanOptions so;
    so.interface = o.interface;
    socket_bus = std::make_unique<SocketCanBus>(so);
    bus = socket_bus.get();
  }

  ActuatorBus actuators(*bus);
  std::vector<std::unique_ptr<Actuator>> owned;
  std::vector<std::unique_ptr<AkMitEmulator>> ak_emus;
  std::vector<std::unique_ptr<Cia402Emulator>> co_emus;
  std::unique_ptr<CanopenMaster> master;
  for (const auto& s : specs) {
    const bool emulated = o.emulate && !listed(o.emulate_missing, s.side);
    if (s.config.protocol == Protocol::kAkMit) {
      const AkModelRanges& ranges = table[s.config.ak_mit.model];
      owned.push_back(std::make_unique<AkMitActuator>(*bus, s.config.ak_mit, ranges,
                                                      s.config.transmission, limits));
      if (emulated) {
        AkMitEmulatorConfig ec;
        ec.motor_id = static_cast<std::uint8_t>(s.config.ak_mit.motor_id);
        ec.reply_can_id = static_cast<std::uint32_t>(s.config.ak_mit.reply_can_id);
        ec.ranges = ranges.ranges();
        ak_emus.push_back(std::make_unique<AkMitEmulator>(*drive_ep, ec));
        if (listed(o.emulate_fault, s.side)) ak_emus.back()->set_error_code(1);
      }
    } else {
      owned.push_back(
          std::make_unique<Cia402Actuator>(*bus, s.config.cia402, s.config.transmission, limits));
      if (!master) {
        master = std::make_unique<CanopenMaster>(
            *bus, static_cast<std::uint8_t>(s.config.cia402.host_node_id),
            s.config.cia402.heartbeat_period_ms);
        actuators.set_canopen_master(master.get());
      }
      if (emulated) {
        Cia402EmulatorConfig ec;
        ec.node_id = static_cast<std::uint8_t>(s.config.cia402.node_id);
        co_emus.push_back(std::make_unique<Cia402Emulator>(*drive_ep, ec));
        if (listed(o.emulate_fault, s.side)) co_emus.back()->inject_fault(0x4310);
      }
    }
    actuators.attach(s.side, owned.back().get());
  }

  // The tick loop at 1 kHz: real time on a real bus, simulated time when emulating.
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t now_ns = 0;
  auto step_emulators = [&](std::int64_t t) {
    if (!o.emulate) return;
    CanFrame f;
    while (drive_ep->receive(f, 0)) {
      for (auto& e : ak_emus) e->handle(f, t);
      for (auto& e : co_emus) e->handle(f, t);
    }
    for (auto& e : co_emus) e->advance(t);
  };
  std::array<ActuatorFeedback, kSideCount> fb{};
  auto tick = [&] {
    now_ns += 1'000'000;
    if (o.emulate) {
      wire.set_time_ns(now_ns);
    } else {
      std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(now_ns));
    }
    actuators.poll(now_ns);
    actuators.feedback(fb, now_ns);
    actuators.command({0.0, 0.0}, now_ns);  // zero torque, every tick
    step_emulators(now_ns);
  };
  auto settled = [&] {
    for (auto& a : owned) {
      if (a->status().state == ActuatorState::kStarting) return false;
    }
    return true;
  };
  actuators.enable_all(now_ns);
  step_emulators(now_ns);
  const auto max_ticks = static_cast<std::int64_t>(o.timeout_s * 1000.0) + 100;
  for (std::int64_t i = 0; i < max_ticks && !settled(); ++i) tick();
  for (int i = 0; i < 50; ++i) tick();  // a few round trips of feedback at zero torque
  std::array<ActuatorStatus, kSideCount> final_status{};
  std::array<std::string, kSideCount> diag{};
  for (std::size_t i = 0; i < kSideCount; ++i) {
    if (Actuator* a = actuators.actuator(static_cast<Side>(i))) {
      final_status[i] = a->status();
      diag[i] = a->diagnostic();
    }
  }
  actuators.disable_all(now_ns);
  step_emulators(now_ns);

  std::printf("%-6s %-8s %-4s %-18s %12s %14s %10s %10s\n", "side", "protocol", "id", "state",
              "position_rad", "temperature_c", "error", "rtt_us");
  int failures = 0;
  for (std::size_t i = 0; i < kSideCount; ++i) {
    Actuator* a = actuators.actuator(static_cast<Side>(i));
    if (a == nullptr) continue;
    const ActuatorStatus& st = final_status[i];
    const bool ok = st.state == ActuatorState::kEnabled && fb[i].fresh && !st.drive_fault;
    char rtt[32] = "-";
    if (st.round_trip_ns >= 0) {
      std::snprintf(rtt, sizeof rtt, "%.0f", static_cast<double>(st.round_trip_ns) * 1e-3);
    }
    std::printf("%-6s %-8s %-4u %-18s %12.4f %14.1f %#10x %10s\n",
                std::string(side_name(static_cast<Side>(i))).c_str(), a->protocol(), a->node_id(),
                actuator_state_name(st.state), fb[i].position_rad, fb[i].temperature_c,
                st.error_code, rtt);
    if (!ok) {
      ++failures;
      std::fprintf(stderr, "hesa actuators check: %s drive not ready: %s\n",
                   std::string(side_name(static_cast<Side>(i))).c_str(), diag[i].c_str());
    }
  }
  std::printf("bus %s: %s, %llu frames sent, %llu received, %llu unclaimed%s\n",
              o.emulate ? "in-process (emulated drives)" : o.interface.c_str(),
              bus_state_name(actuators.state()),
              static_cast<unsigned long long>(bus->counters().tx_frames),
              static_cast<unsigned long long>(bus->counters().rx_frames),
              static_cast<unsigned long long>(actuators.unclaimed_frames()),
              o.emulate ? "; rtt counted in 1 ms simulated ticks" : "");
  if (actuators.state() == BusState::kBusOff) ++failures;
  if (failures > 0) {
    std::fprintf(stderr, "hesa actuators check: %d drive(s) missing or faulty\n", failures);
    return kExitFailure;
  }
  return kExitOk;
}

void register_actuators(CLI::App& root, Commands& commands) {
  CLI::App* group = root.add_subcommand("actuators", "hip drives over CAN");
  group->require_subcommand(1);
  auto opts = std::make_shared<CheckOptions>();
  CLI::App* check = group->add_subcommand("check", "bring each drive up at zero torque and report");
  check->add_option("--config", opts->config_path,
                    "device file: drives from `actuators`, limits from `safety`");
  check->add_option_function<std::string>(
      "--interface",
      [opts](const std::string& v) {
        opts->interface = v;
        opts->interface_given = true;
      },
      "SocketCAN interface (default: the file's, else can0)");
  check->add_option("--drive", opts->drives,
                    "SIDE:PROTOCOL:ID[:MODEL], e.g. right:ak_mit:1:ak80_9 or left:cia402:3");
  check->add_option("--ak-reply-id", opts->reply_can_id, "CAN id AK drives answer on")
      ->capture_default_str()
      ->check(CLI::Range(0, 0x7FF));
  check
      ->add_option("--torque-max-nm", opts->torque_max_nm,
                   "S1 torque limit (joint N*m) with --drive: bounds commands, written to 0x6072")
      ->check(finite_range(0.1, 60.0));
  check->add_option("--timeout-s", opts->timeout_s, "start-up time allowed per check")
      ->capture_default_str()
      ->check(finite_range(0.05, 30.0));
  check->add_flag("--emulate", opts->emulate, "run against drive emulators on an in-process bus");
  check->add_option("--emulate-missing", opts->emulate_missing,
                    "with --emulate: no emulator on this side (left/right)");
  check->add_option("--emulate-fault", opts->emulate_fault,
                    "with --emulate: the drive on this side reports a fault");
  commands.push_back({check, [opts] { return run_check(*opts); }});
}

}  // namespace

HESA_REGISTER_COMMAND("actuators", register_actuators);

}  // namespace hesa::app

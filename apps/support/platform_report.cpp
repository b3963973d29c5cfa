#include "apps/support/platform_report.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "controller/runtime/realtime.hpp"

namespace hesa {
namespace {

std::string read_line(const char* path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

/// Whether `cpu` is in a kernel CPU list such as "2-3,6".
bool cpu_in_list(const std::string& list, int cpu) {
  std::stringstream in(list);
  std::string part;
  while (std::getline(in, part, ',')) {
    if (part.empty()) continue;
    const auto dash = part.find('-');
    try {
      const int lo = std::stoi(part.substr(0, dash));
      const int hi = dash == std::string::npos ? lo : std::stoi(part.substr(dash + 1));
      if (cpu >= lo && cpu <= hi) return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  return false;
}

std::string limit_text(rlim_t v) {
  return v == RLIM_INFINITY ? std::string("unlimited") : std::to_string(v);
}

void probe_fifo(PlatformFacts& f) {
  const runtime::RealtimeConfig rt;  // the control thread's priority
  int rc = 0;
  std::thread probe([&rc, priority = rt.fifo_priority] {
    sched_param param{};
    param.sched_priority = priority;
    rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  });
  probe.join();
  f.fifo = rc == 0;
  if (!f.fifo) {
    rlimit r{};
    getrlimit(RLIMIT_RTPRIO, &r);
    f.fifo_note = std::string(std::strerror(rc)) + "; RLIMIT_RTPRIO " + limit_text(r.rlim_cur) +
                  ", priority " + std::to_string(rt.fifo_priority) + " needed";
  }
}

void probe_memory_lock(PlatformFacts& f) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    f.memory_locked = true;
    munlockall();  // the control thread locks it again when it starts
    return;
  }
  const int e = errno;
  rlimit r{};
  getrlimit(RLIMIT_MEMLOCK, &r);
  f.memory_note = std::string(std::strerror(e)) + "; RLIMIT_MEMLOCK " + limit_text(r.rlim_cur) +
                  (r.rlim_cur == RLIM_INFINITY ? "" : " bytes");
}

std::string can_text(const PlatformFacts& f) {
  const CanLinkInfo& c = f.can;
  if (!c.error.empty()) return f.can_interface + ": not readable (" + c.error + ")";
  if (!c.exists) return f.can_interface + ": no such interface";
  std::string s = f.can_interface + ": " + (c.kind.empty() ? "kind unknown" : c.kind) + ", " +
                  (c.up ? "up" : "down");
  if (c.kind == "vcan") return s + ", a virtual bus (no bitrate; no drive can be on it)";
  s += c.bitrate_bps > 0 ? ", " + std::to_string(c.bitrate_bps) + " bit/s" : ", bitrate unknown";
  if (c.has_state) s += std::string(", ") + can_state_name(c.state);
  return s;
}

}  // namespace

PlatformFacts read_platform(const HesaConfig& config, const RunOptions& options) {
  PlatformFacts f;
  utsname u{};
  if (uname(&u) == 0) f.kernel = std::string(u.release) + " " + u.version;
  f.preempt_rt =
      read_line("/sys/kernel/realtime") == "1" || f.kernel.find("PREEMPT_RT") != std::string::npos;
  f.realtime_requested = options.realtime;
  if (options.realtime) {
    probe_fifo(f);
    probe_memory_lock(f);
  }
  f.isolated_cpus = read_line("/sys/devices/system/cpu/isolated");
  f.cpu = options.cpu;
  f.cpu_isolated = f.cpu >= 0 && cpu_in_list(f.isolated_cpus, f.cpu);
  for (const ImuDeviceConfig& d : config.devices.device) {
    if (d.present && d.source != ImuSource::kSimulated) f.real_imus = true;
  }
  for (const ActuatorConfig& a : config.actuators.hip) {
    if (a.present && a.protocol != ActuatorProtocol::kSimulated) f.real_drives = true;
  }
  f.can_interface = config.actuators.can_interface;
  if (f.real_drives) f.can = query_can_link(f.can_interface);
  return f;
}

std::string describe_platform(const PlatformFacts& f) {
  const std::string p = "hesa run: platform: ";
  std::string s = p + "kernel " + f.kernel + ": " +
                  (f.preempt_rt ? "PREEMPT_RT"
                                : "not PREEMPT_RT (wake-up latency is not bounded; S11 latches "
                                  "repeated deadline overruns)") +
                  "\n";
  if (!f.realtime_requested) {
    s += p + "SCHED_FIFO and memory locking not requested (--no-realtime)\n";
  } else {
    s += p + "SCHED_FIFO priority 80: " + (f.fifo ? "granted" : "refused (" + f.fifo_note + ")") +
         "\n";
    s += p + "memory locking (mlockall): " +
         (f.memory_locked ? "granted" : "refused (" + f.memory_note + ")") + "\n";
  }
  s += p + "isolated CPUs: " + (f.isolated_cpus.empty() ? "none" : f.isolated_cpus);
  if (f.cpu >= 0) {
    s += "; control thread on CPU " + std::to_string(f.cpu) +
         (f.cpu_isolated ? " (isolated)" : " (not isolated: other tasks share it)");
  }
  s += "\n";
  s += p + "devices: " + (f.real_imus ? "real yIMUs" : "simulated yIMUs") + ", " +
       (f.real_drives ? "real drives" : "no real drives") +
       (f.real_imus || f.real_drives ? " (preconditions enforced)"
                                     : " (preconditions reported, not enforced)") +
       "\n";
  if (f.real_drives) s += p + "CAN " + can_text(f) + "\n";
  return s;
}

std::vector<std::string> platform_refusals(const PlatformFacts& f) {
  std::vector<std::string> r;
  if (!f.real_imus && !f.real_drives) return r;
  if (!f.realtime_requested) {
    r.push_back(
        "--no-realtime with real devices: the control thread would run without SCHED_FIFO and "
        "locked memory; drop --no-realtime");
  } else {
    if (!f.fifo) {
      r.push_back("SCHED_FIFO for the control thread was refused (" + f.fifo_note +
                  "): start hesa as the hesa service (LimitRTPRIO=90 in hesa.service), or give "
                  "this user an rtprio limit of 80 or more (/etc/security/limits.d/), or run it "
                  "as root");
    }
    if (!f.memory_locked) {
      r.push_back("memory locking was refused (" + f.memory_note +
                  "): page faults would delay ticks; start hesa as the hesa service "
                  "(LimitMEMLOCK=infinity in hesa.service), or give this user an unlimited "
                  "memlock limit (/etc/security/limits.d/)");
    }
  }
  if (!f.real_drives) return r;
  const std::string key = "actuators.can_interface: " + f.can_interface + ": ";
  const std::string up = "`ip link set " + f.can_interface + " up type can bitrate " +
                         std::to_string(kDriveCanBitrateBps) + "`";
  const CanLinkInfo& c = f.can;
  if (!c.error.empty()) {
    r.push_back(key + "its state cannot be read (" + c.error +
                "); check it with `ip -details link show " + f.can_interface + "`");
  } else if (!c.exists) {
    r.push_back(key + "no such interface: connect the CAN adapter, or set actuators.can_interface");
  } else if (!c.up) {
    r.push_back(key + "the interface is down: bring it up at the drives' bitrate (" + up + ")");
  } else if (c.kind == "can") {
    if (c.bitrate_bps != kDriveCanBitrateBps) {
      r.push_back(key + "bitrate " +
                  (c.bitrate_bps == 0 ? std::string("unknown") : std::to_string(c.bitrate_bps)) +
                  " bit/s, the drives use " + std::to_string(kDriveCanBitrateBps) +
                  " (MIT mode): `ip link set " + f.can_interface + " down` then " + up);
    }
    if (c.has_state && c.state != kCanStateErrorActive && c.state != kCanStateErrorWarning) {
      r.push_back(key + "the controller is " + can_state_name(c.state) +
                  ": check the bus (wiring, 120 ohm termination at both ends, drives powered), "
                  "then restart it (`ip link set " +
                  f.can_interface + " down` then " + up + ")");
    }
  }
  return r;
}

void check_platform(const HesaConfig& config, const RunOptions& options) {
  const PlatformFacts facts = read_platform(config, options);
  if (!options.quiet) std::fputs(describe_platform(facts).c_str(), stderr);
  const std::vector<std::string> refusals = platform_refusals(facts);
  if (refusals.empty()) return;
  std::string text = options.config_path + ": refused to run real devices on this machine:";
  for (const std::string& s : refusals) text += "\n  - " + s;
  throw std::runtime_error(text);
}

}  // namespace hesa

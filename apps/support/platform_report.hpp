// `hesa run`'s platform check, before the control thread starts: what the machine grants the
// controller (PREEMPT_RT kernel, SCHED_FIFO and memory locking for the control thread, CPU
// isolation, the drives' CAN interface: kind, state, bitrate), printed at start. With real
// devices or drives, a missing safety-relevant precondition refuses the run with a message
// naming the fix; simulated devices are only reported on (they run on any machine).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apps/support/can_link.hpp"
#include "apps/support/hesa_config.hpp"
#include "apps/support/runner.hpp"

namespace hesa {

/// The AK drives' CAN bitrate in MIT mode (the only drive protocol `hesa run` drives).
inline constexpr std::uint32_t kDriveCanBitrateBps = 1'000'000;

struct PlatformFacts {
  std::string kernel;              ///< uname release and version
  bool preempt_rt = false;         ///< /sys/kernel/realtime is 1, or the version says PREEMPT_RT
  bool realtime_requested = true;  ///< not --no-realtime
  bool fifo = false;               ///< a probe thread got SCHED_FIFO at the control priority
  std::string fifo_note;           ///< why not
  bool memory_locked = false;      ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded (undone)
  std::string memory_note;         ///< why not
  std::string isolated_cpus;       ///< /sys/devices/system/cpu/isolated ("" none)
  int cpu = -1;                    ///< --cpu (-1: none)
  bool cpu_isolated = false;       ///< --cpu is in isolated_cpus
  bool real_imus = false;          ///< a yIMU with source serial or i2c
  bool real_drives = false;        ///< a drive with a protocol other than simulated
  std::string can_interface;       ///< actuators.can_interface (checked with real drives)
  CanLinkInfo can;
};

/// Reads the facts (probes SCHED_FIFO on a short-lived thread and mlockall when real time is
/// requested). Start-up only.
PlatformFacts read_platform(const HesaConfig& config, const RunOptions& options);

/// One "hesa run: platform: ..." line per fact.
std::string describe_platform(const PlatformFacts& facts);

/// For real devices or drives: each missing safety-relevant precondition, with its fix (empty:
/// none missing, and always empty with simulated devices and drives only).
std::vector<std::string> platform_refusals(const PlatformFacts& facts);

/// read_platform + describe_platform (to stderr unless options.quiet) + platform_refusals:
/// throws std::runtime_error listing every refusal.
void check_platform(const HesaConfig& config, const RunOptions& options);

}  // namespace hesa

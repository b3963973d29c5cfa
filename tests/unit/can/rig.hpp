// A host and emulated drives on one InProcessBus, stepped in simulated time (1 kHz ticks).
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "drivers/can/actuator_bus.hpp"
#include "drivers/can/in_process_bus.hpp"

namespace hesa::can::test {

inline constexpr std::int64_t kTickNs = 1'000'000;

struct Rig {
  InProcessBus wire;
  InProcessEndpoint& host = wire.add_endpoint();
  InProcessEndpoint& drives = wire.add_endpoint();
  ActuatorBus actuators{host};
  std::array<ActuatorFeedback, kSideCount> feedback{};
  std::array<double, kSideCount> torque_nm{};
  std::int64_t now_ns = 0;
  std::function<void(std::int64_t)> step_drives;  ///< emulators' step(now)

  /// One tick in the device order: receive, feedback, command, then the drives react.
  void tick() {
    now_ns += kTickNs;
    wire.set_time_ns(now_ns);
    actuators.poll(now_ns);
    actuators.feedback(feedback, now_ns);
    actuators.command(torque_nm, now_ns);
    if (step_drives) step_drives(now_ns);
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  template <typename Pred>
  int run_until(Pred pred, int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      if (pred()) return i + 1;
    }
    return -1;
  }
};

}  // namespace hesa::can::test

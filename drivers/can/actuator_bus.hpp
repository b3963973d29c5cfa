// The hip drives of one CAN bus, per tick: poll() hands every received frame to the actuator
// that owns it (a frame no drive claims is rejected as kUnknownId and counted, S29), feedback()
// fills TickInput::actuators, command() sends TickOutput's torques (and, when a CiA 402 drive is
// present, one SYNC and the host heartbeat per tick). Used by the device runner, `hesa actuators
// check` and the simulator (with InProcessBus endpoints and the emulators).
#pragma once

#include <array>
#include <cstdint>

#include "common/body.hpp"
#include "common/tick.hpp"
#include "drivers/can/actuator.hpp"
#include "drivers/can/bus.hpp"
#include "drivers/can/cia402_actuator.hpp"

namespace hesa::can {

class ActuatorBus {
 public:
  explicit ActuatorBus(CanBus& bus) noexcept : bus_(bus) {}

  /// Start-up only. `actuator` must outlive this object; nullptr leaves the side absent.
  void attach(Side side, Actuator* actuator) noexcept { actuators_[index(side)] = actuator; }
  /// Start-up only: the SYNC / host-heartbeat producer (needed by CiA 402 drives).
  void set_canopen_master(CanopenMaster* master) noexcept { master_ = master; }

  /// Drains the receive queue (non-blocking) into the actuators; returns frames read. rt-safe.
  std::size_t poll(std::int64_t now_ns) noexcept;
  /// Offers one frame (for callers that receive themselves). rt-safe.
  FrameOwner dispatch(const CanFrame& frame, std::int64_t now_ns) noexcept;
  /// Feedback per side (absent sides: present = false) and the bus state (S28). Unclaimed
  /// frames since the last call are added to every present side's rejected_frames. rt-safe.
  void feedback(std::array<ActuatorFeedback, kSideCount>& out, std::int64_t now_ns) noexcept;
  BusState state() const noexcept { return bus_.state(); }
  /// Sends this tick's commands, then SYNC + heartbeat. rt-safe.
  void command(const std::array<double, kSideCount>& joint_torque_nm, std::int64_t now_ns) noexcept;
  void enable_all(std::int64_t now_ns) noexcept;
  void disable_all(std::int64_t now_ns) noexcept;

  Actuator* actuator(Side side) const noexcept { return actuators_[index(side)]; }
  std::uint64_t unclaimed_frames() const noexcept { return unclaimed_total_; }
  const CanFrame& last_unclaimed() const noexcept { return last_unclaimed_; }
  CanBus& bus() noexcept { return bus_; }

 private:
  CanBus& bus_;
  std::array<Actuator*, kSideCount> actuators_{};
  CanopenMaster* master_ = nullptr;
  std::uint64_t unclaimed_total_ = 0;
  std::uint32_t unclaimed_since_feedback_ = 0;
  CanFrame last_unclaimed_;
};

}  // namespace hesa::can

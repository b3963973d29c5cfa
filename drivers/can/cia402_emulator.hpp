// An emulated CANopen CiA 402 drive on any CanBus: NMT, SDO server over a small object
// dictionary, PDO mapping (generic: TPDOs are packed from whatever was mapped), the 402 state
// machine, CST torque, heartbeat producer (0x1017) and consumer (0x1016: a missing host
// heartbeat raises EMCY 0x8130 and a fault), EMCY and faults on demand. The plant is set by the
// caller; nothing here reads a clock.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/can/bus.hpp"
#include "drivers/can/canopen.hpp"
#include "drivers/can/cia402.hpp"

namespace hesa::can {

struct Cia402EmulatorConfig {
  std::uint8_t node_id = 1;
  double rated_torque_nm = 2.5;          ///< 0x6076 (stored in mN·m)
  std::int32_t position_counts_per_rev = 16384;
  bool accept_cst = true;                ///< false: 0x6060 = 10 is aborted (value range)
};

class Cia402Emulator {
 public:
  Cia402Emulator(CanBus& bus, const Cia402EmulatorConfig& config) noexcept;

  /// Reads every pending frame, answers, and produces heartbeats due by now_ns. rt-safe.
  void step(std::int64_t now_ns) noexcept;
  /// One received frame; returns whether this node used it. rt-safe.
  bool handle(const CanFrame& frame, std::int64_t now_ns) noexcept;
  /// Heartbeat production and consumer supervision up to now_ns (step() calls it). rt-safe.
  void advance(std::int64_t now_ns) noexcept;

  void set_motion(double position_rad, double velocity_rad_s) noexcept;
  /// Torque applied now (0 unless operation enabled), bounded by 0x6072.
  double applied_torque_nm() const noexcept;
  cia402::DriveState state() const noexcept { return state_; }
  canopen::NmtState nmt_state() const noexcept { return nmt_; }
  std::uint16_t max_torque_permille() const noexcept { return max_torque_pm_; }
  std::int16_t target_torque_permille() const noexcept { return target_pm_; }
  std::uint16_t controlword() const noexcept { return controlword_; }
  std::uint16_t heartbeat_period_ms() const noexcept { return heartbeat_ms_; }
  std::uint32_t consumer_heartbeat() const noexcept { return consumer_; }
  std::uint64_t syncs_received() const noexcept { return syncs_; }

  // Faults on demand.
  /// EMCY with this code, then fault reaction → fault (S30 tests).
  void inject_fault(std::uint16_t emcy_code) noexcept;
  void clear_fault() noexcept { fault_present_ = false; }
  void set_silent(bool silent) noexcept { silent_ = silent; }  ///< stop sending anything
  void set_heartbeat_enabled(bool on) noexcept { heartbeat_on_ = on; }
  /// Abort SDO access to `index` with `code` (0 clears).
  void refuse_object(std::uint16_t index, std::uint32_t code) noexcept {
    refused_index_ = index;
    refused_code_ = code;
  }

 private:
  bool read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                   std::uint8_t& size, std::uint32_t& abort) const noexcept;
  bool write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                    std::uint32_t& abort) noexcept;
  void on_sdo(const canopen::Sdo& s) noexcept;
  void on_sync() noexcept;
  void send(const CanFrame& f) noexcept;
  void emcy(std::uint16_t code) noexcept;
  void set_controlword(std::uint16_t cw) noexcept;

  struct Pdo {
    std::uint32_t cob_id = 0x80000000u;
    std::uint8_t type = 255;
    std::uint8_t count = 0;
    std::array<std::uint32_t, canopen::kMaxPdoEntries> entries{};
  };

  CanBus& bus_;
  Cia402EmulatorConfig config_;
  canopen::NmtState nmt_ = canopen::NmtState::kPreOperational;
  cia402::DriveState state_ = cia402::DriveState::kSwitchOnDisabled;
  std::uint16_t controlword_ = 0;
  std::int16_t target_pm_ = 0;
  std::int8_t mode_ = 0;
  std::uint16_t max_torque_pm_ = 1000;
  std::uint16_t heartbeat_ms_ = 0;
  std::uint32_t consumer_ = 0;
  std::array<Pdo, 4> rpdo_{};
  std::array<Pdo, 4> tpdo_{};
  std::int64_t now_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t last_host_heartbeat_ns_ = -1;
  bool heartbeat_on_ = true;
  bool boot_sent_ = false;
  bool silent_ = false;
  bool fault_present_ = false;
  bool consumer_fault_ = false;  ///< the fault came from the heartbeat consumer
  std::uint8_t error_register_ = 0;
  std::uint16_t refused_index_ = 0;
  std::uint32_t refused_code_ = 0;
  double position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
  std::uint64_t syncs_ = 0;
};

}  // namespace hesa::can

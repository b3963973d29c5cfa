#include "drivers/can/ak_mit_emulator.hpp"

#include <cmath>
#include <limits>

namespace hesa::can {

AkMitEmulator::AkMitEmulator(CanBus& bus, const AkMitEmulatorConfig& config) noexcept
    : bus_(bus),
      config_(config),
      temperature_c_(config.temperature_c),
      torque_reading_nm_(std::numeric_limits<double>::quiet_NaN()) {}

void AkMitEmulator::step(std::int64_t now_ns) noexcept {
  CanFrame f;
  while (bus_.receive(f, 0)) handle(f, now_ns);
}

bool AkMitEmulator::handle(const CanFrame& f, std::int64_t now_ns) noexcept {
  if (f.id != config_.motor_id || f.extended || f.remote || f.error) return false;
  if (now_ns < silent_until_ns_) return true;  // busy after set-zero: ignores everything
  AkSpecial which{};
  if (decode_ak_special(f, which)) {
    switch (which) {
      case AkSpecial::kEnterMotorMode: motor_mode_ = true; break;
      case AkSpecial::kExitMotorMode:
        motor_mode_ = false;
        command_ = MitCommand{};
        break;
      case AkSpecial::kSetZero:
        zero_rad_ = position_rad_;
        silent_until_ns_ = now_ns + 1'000'000'000;  // "goes silent for about a second"
        return true;
    }
    reply(now_ns);
    return true;
  }
  MitCommand c;
  if (decode_mit_command(f, config_.ranges, c) != Reject::kNone) return true;  // bad DLC: ignored
  ++commands_;
  last_command_ns_ = now_ns;
  if (motor_mode_) command_ = c;
  reply(now_ns);
  return true;
}

void AkMitEmulator::set_motion(double position_rad, double velocity_rad_s) noexcept {
  position_rad_ = position_rad;
  velocity_rad_s_ = velocity_rad_s;
}

double AkMitEmulator::applied_torque_nm() const noexcept {
  if (!motor_mode_ || error_code_ != 0) return 0.0;
  const double p = position_rad_ - zero_rad_;
  const double t = command_.kp_nm_rad * (command_.position_rad - p) +
                   command_.kd_nm_s_rad * (command_.velocity_rad_s - velocity_rad_s_) +
                   command_.torque_nm;
  return std::fmax(config_.ranges.torque_min_nm, std::fmin(config_.ranges.torque_max_nm, t));
}

void AkMitEmulator::reply(std::int64_t /*now_ns*/) noexcept {
  if (silent_) return;
  MitReply r;
  r.motor_id = answer_as_ != 0 ? answer_as_ : config_.motor_id;
  r.position_rad = position_rad_ - zero_rad_;
  r.velocity_rad_s = velocity_rad_s_;
  r.torque_nm = std::isnan(torque_reading_nm_) ? applied_torque_nm() : torque_reading_nm_;
  const double raw = std::round(temperature_c_ - config_.temperature_offset_c);
  r.temperature_raw = static_cast<std::uint8_t>(std::fmax(0.0, std::fmin(255.0, raw)));
  r.error_code = error_code_;
  CanFrame f = encode_mit_reply(config_.reply_can_id, r, config_.ranges);
  f.length = reply_length_ > 8 ? std::uint8_t{8} : reply_length_;
  if (bus_.send(f) == TxResult::kOk) ++replies_;
}

}  // namespace hesa::can

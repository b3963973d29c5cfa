#include "sim/fault_injection.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::sim {

std::optional<FaultKind> fault_kind_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    if (kFaultKindNames[i] == name) return static_cast<FaultKind>(i);
  }
  return std::nullopt;
}

void check_fault_within(const FaultSpec& f, double scenario_duration_s,
                        const std::string& scenario_name) {
  if (f.start_s < scenario_duration_s) return;
  throw std::invalid_argument(
      "fault " + std::string(kFaultKindNames[static_cast<std::size_t>(f.kind)]) + "@" +
      std::to_string(f.start_s) + ": starts at or after the end of scenario " + scenario_name +
      " (" + std::to_string(scenario_duration_s) +
      " s): it would never be injected; give a start below the scenario's duration");
}

FaultSpec parse_fault_spec(const std::string& text) {
  auto fail = [&](const std::string& why) {
    std::string kinds;
    for (auto k : kFaultKindNames) kinds += (kinds.empty() ? "" : ", ") + std::string(k);
    throw std::invalid_argument("fault '" + text + "': " + why +
                                "; expected KIND@START_S[+DURATION_S][:DEVICE|SIDE] with KIND "
                                "one of " +
                                kinds);
  };
  const auto at = text.find('@');
  if (at == std::string::npos) fail("no '@'");
  const auto kind = fault_kind_from_name(std::string_view(text).substr(0, at));
  if (!kind) fail("unknown fault kind");
  FaultSpec f;
  f.kind = *kind;
  std::string rest = text.substr(at + 1);
  std::string target;
  if (const auto colon = rest.find(':'); colon != std::string::npos) {
    target = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  try {
    std::size_t used = 0;
    const auto plus = rest.find('+');
    const std::string start = rest.substr(0, plus);
    f.start_s = std::stod(start, &used);
    if (used != start.size()) fail("start '" + start + "' is not a number of seconds");
    if (plus != std::string::npos) {
      const std::string duration = rest.substr(plus + 1);
      f.duration_s = std::stod(duration, &used);
      if (used != duration.size()) fail("duration '" + duration + "' is not a number of seconds");
    }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception&) {
    fail("start or duration is not a number");
  }
  if (!std::isfinite(f.start_s) || !(f.start_s >= 0.0) || !std::isfinite(f.duration_s) ||
      !(f.duration_s > 0.0)) {
    fail("start must be a finite number >= 0 and duration a finite number > 0");
  }
  if (!target.empty()) {
    if (target == "left" || target == "right") {
      f.side = target == "left" ? Side::kLeft : Side::kRight;
      f.device = thigh_of(f.side);
    } else if (auto d = device_from_name(target)) {
      f.device = *d;
      f.side = *d == DeviceId::kThighLeft ? Side::kLeft : Side::kRight;
    } else {
      fail("unknown device or side '" + target + "'");
    }
  }
  return f;
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, double accel_range_g,
                             double gyro_range_dps, SampleUnits units)
    : faults_(std::move(faults)),
      accel_full_scale_(units == SampleUnits::kRaw ? 32767.0
                                                   : accel_range_g * kStandardGravity_m_s2),
      gyro_full_scale_(units == SampleUnits::kRaw ? 32767.0 : deg_to_rad(gyro_range_dps)),
      units_(units) {
  (void)units_;
}

namespace {
void clamp_raw(ChipReading& c) noexcept {
  for (auto& v : c.accel) v = std::fmax(-32768.0, std::fmin(32767.0, std::round(v)));
  for (auto& v : c.gyro) v = std::fmax(-32768.0, std::fmin(32767.0, std::round(v)));
}
}  // namespace

bool FaultInjector::apply_sample(DeviceSample& s, double t_s) noexcept {
  const std::size_t d = index(s.device);
  bool keep = true;
  bool stuck_now = false;
  for (const FaultSpec& f : faults_) {
    if (f.device != s.device) continue;
    const bool on = active(f, t_s);
    switch (f.kind) {
      case FaultKind::kImuDropout:
        if (on) keep = false;
        break;
      case FaultKind::kImuStuck:
        if (on) {
          stuck_now = true;
          if (!stuck_valid_[d]) {
            stuck_sample_[d] = s;
            stuck_valid_[d] = true;
          }
          const auto stamp = s.stamp_ns;
          const auto seq = s.seq;
          s = stuck_sample_[d];
          s.stamp_ns = stamp;
          s.seq = seq;
        }
        break;
      case FaultKind::kImuSaturation:
        if (on) {
          s.chip1.accel[2] = accel_full_scale_;
          if (s.has_chip2) s.chip2.accel[2] = -accel_full_scale_;
        }
        break;
      case FaultKind::kImuNan:
        if (on) s.chip1.gyro[0] = s.chip2.gyro[0] = std::numeric_limits<double>::quiet_NaN();
        break;
      case FaultKind::kTimestampJump:
        // The device clock jumps 2 s ahead at onset and stays ahead.
        if (t_s >= f.start_s) jump_ns_[d] = 2'000'000'000;
        break;
      case FaultKind::kDeadChip:
        if (on && s.has_chip2) s.chip2 = ChipReading{};
        break;
      case FaultKind::kChipDisagreement:
        if (on && s.has_chip2) {
          // 40 °/s and 4 m/s² on chip 2 only: beyond the S23 thresholds.
          const double g = units_ == SampleUnits::kRaw ? 40.0 * 32768.0 / 500.0 : deg_to_rad(40.0);
          const double a = units_ == SampleUnits::kRaw ? 4.0 / kStandardGravity_m_s2 * 8192.0 : 4.0;
          s.chip2.gyro[0] += g;
          s.chip2.accel[0] += a;
          if (units_ == SampleUnits::kRaw) clamp_raw(s.chip2);
        }
        break;
      case FaultKind::kSequenceGaps:
        // Lose 5 of every 6 samples while active: bursts longer than the S20 limit.
        if (on && (gap_counter_++ % 6) != 0) keep = false;
        break;
      case FaultKind::kOverspeed:
        if (on) {
          // The thigh's flexion-axis rate (device z, nominal mounting) pinned at the gyro's
          // positive full scale: the fastest flexion the sensor can report.
          s.chip1.gyro[2] = gyro_full_scale_;
          if (s.has_chip2) s.chip2.gyro[2] = -gyro_full_scale_;  // chip 2: z opposed
        }
        break;
      default:
        break;
    }
  }
  if (!stuck_now) stuck_valid_[d] = false;
  s.stamp_ns += jump_ns_[d];
  return keep;
}

void FaultInjector::apply_tick(TickInput& in, double t_s) noexcept {
  for (const FaultSpec& f : faults_) {
    if (!active(f, t_s)) continue;
    switch (f.kind) {
      case FaultKind::kEmergencyStop:
        in.op.emergency_stop = true;
        break;
      case FaultKind::kOperatorLinkLoss:
        in.op.link_alive = false;
        break;
      case FaultKind::kControlOverrun:
        in.previous_tick_overran = true;
        break;
      default:
        break;
    }
  }
}

HardwareFaults FaultInjector::hardware(double t_s) const noexcept {
  HardwareFaults h;
  h.drive_temperature_c.fill(std::numeric_limits<double>::quiet_NaN());
  for (const FaultSpec& f : faults_) {
    if (!active(f, t_s)) continue;
    const std::size_t s = index(f.side);
    switch (f.kind) {
      case FaultKind::kFeedbackLoss:
        h.drive_silent[s] = true;
        break;
      case FaultKind::kBusOff:
        h.bus_off = true;
        break;
      case FaultKind::kDriveFault:
        h.drive_error_code[s] = 2;
        break;  // over-current
      case FaultKind::kDriveOverTemperature:
        h.drive_temperature_c[s] = 120.0;
        break;
      case FaultKind::kRangeOfMotion:
        // A push toward flexion that rises over 0.8 s to 350 Nm: against the wearer's hip
        // stiffness it drives the thigh well past the flexion soft limit, slowly enough that
        // the thigh gyro stays within its full scale.
        h.external_hip_torque_nm[s] = 350.0 * std::fmin(1.0, (t_s - f.start_s) / 0.8);
        break;
      default:
        break;
    }
  }
  return h;
}

}  // namespace hesa::sim

// The joint ↔ motor transmission, in one place: gear ratio, direction and zero offset.
// joint_angle = direction·motor_angle / ratio − zero_offset; joint_torque = direction·ratio·
// motor_torque (losses are not modelled). Motor quantities are at the drive's output shaft
// (after an AK's own gearbox; CiA 402 drives report what their encoder sees).
#pragma once

#include "common/schema.hpp"

namespace hesa::can {

struct TransmissionConfig {
  double gear_ratio = 1.0;       ///< motor radians per joint radian (> 0)
  bool inverted = false;         ///< motor + turns the joint toward extension
  double zero_offset_rad = 0.0;  ///< joint angle reading when the motor reads 0 is −this
};
void describe(schema::Section& section, TransmissionConfig& config);

class Transmission {
 public:
  explicit Transmission(const TransmissionConfig& config) noexcept
      : ratio_(config.gear_ratio), sign_(config.inverted ? -1.0 : 1.0),
        offset_rad_(config.zero_offset_rad) {}
  double joint_angle_rad(double motor_rad) const noexcept {  // rt-safe
    return sign_ * motor_rad / ratio_ - offset_rad_;
  }
  double motor_angle_rad(double joint_rad) const noexcept {  // rt-safe
    return sign_ * (joint_rad + offset_rad_) * ratio_;
  }
  double joint_velocity_rad_s(double motor_rad_s) const noexcept { return sign_ * motor_rad_s / ratio_; }
  double motor_velocity_rad_s(double joint_rad_s) const noexcept { return sign_ * joint_rad_s * ratio_; }
  double joint_torque_nm(double motor_nm) const noexcept { return sign_ * motor_nm * ratio_; }
  double motor_torque_nm(double joint_nm) const noexcept { return sign_ * joint_nm / ratio_; }
  double ratio() const noexcept { return ratio_; }

 private:
  double ratio_;
  double sign_;
  double offset_rad_;
};

}  // namespace hesa::can

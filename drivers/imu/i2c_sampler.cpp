#include "drivers/imu/i2c_sampler.hpp"

#include "drivers/imu/frame_sample.hpp"
#include "drivers/imu/mpu6050_registers.hpp"

namespace hesa::imu {

std::string validate(const I2cDeviceConfig& c) {
  if (std::string bad = validate(c.chip); !bad.empty()) return bad;
  if (c.chip1_address < 0x03 || c.chip1_address > 0x77) {
    return "chip1_address = " + std::to_string(c.chip1_address) + ": must be a 7-bit address";
  }
  if (c.chip2_address != -1 &&
      (c.chip2_address < 0x03 || c.chip2_address > 0x77 || c.chip2_address == c.chip1_address)) {
    return "chip2_address = " + std::to_string(c.chip2_address) +
           ": must be -1 (single chip) or a 7-bit address other than chip1_address";
  }
  const double chip_rate = mpu6050::sample_rate_hz(c.chip.dlpf_cfg, c.chip.sample_rate_divider);
  if (!(c.sample_rate_hz > 0.0) || c.sample_rate_hz > chip_rate) {
    return "sample_rate_hz = " + std::to_string(c.sample_rate_hz) +
           ": must be > 0 and at most the chips' output rate " + std::to_string(chip_rate) +
           " Hz (DLPF_CFG " + std::to_string(c.chip.dlpf_cfg) + ", SMPLRT_DIV " +
           std::to_string(c.chip.sample_rate_divider) + ")";
  }
  if (c.stale_after_failures < 1 || c.stale_after_failures > 1000) {
    return "stale_after_failures = " + std::to_string(c.stale_after_failures) + ": must be 1..1000";
  }
  if (!(c.reinit_interval_s >= 0.001 && c.reinit_interval_s <= 10.0)) {
    return "reinit_interval_s = " + std::to_string(c.reinit_interval_s) + ": must be 0.001..10";
  }
  return "";
}

I2cSampler::I2cSampler(I2cBus& bus, const I2cDeviceConfig& config, DeviceId device)
    : config_(config),
      device_(device),
      chip1_(bus, static_cast<std::uint8_t>(config.chip1_address), config.chip),
      chip2_(bus, static_cast<std::uint8_t>(config.chip2_address < 0 ? 0 : config.chip2_address),
             config.chip) {}

std::string I2cSampler::initialise() {
  initialised_ = false;
  if (std::string bad = chip1_.initialise(); !bad.empty()) return bad;
  if (config_.chip2_address >= 0) {
    if (std::string bad = chip2_.initialise(); !bad.empty()) return bad;
  }
  initialised_ = true;
  consecutive_failures_ = 0;
  return "";
}

SampleResult I2cSampler::sample(std::int64_t now_ns, DeviceSample& out) {
  const std::uint16_t seq = seq_;
  seq_ = static_cast<std::uint16_t>(seq_ + 1);
  ChipRaw c1;
  ChipRaw c2;
  std::uint32_t failed = 0;
  int e = initialised_ ? chip1_.read(c1, failed) : EAGAIN;
  if (e == 0 && config_.chip2_address >= 0) e = chip2_.read(c2, failed);
  failed_transfers_ += failed;
  if (e != 0) {
    last_errno_ = e;
    ++failed_samples_;
    if (++consecutive_failures_ >= config_.stale_after_failures && initialised_) {
      initialised_ = false;
      return SampleResult::kLost;
    }
    return SampleResult::kFailed;
  }
  consecutive_failures_ = 0;
  YimuFrame frame;
  frame.seq = seq;
  frame.flags = config_.chip2_address >= 0 ? kFlagChip2Present : 0;
  frame.chip1 = c1;
  frame.chip2 = c2;
  out = to_device_sample(frame, device_, now_ns);
  return SampleResult::kSample;
}

}  // namespace hesa::imu

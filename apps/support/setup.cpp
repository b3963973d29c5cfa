#include "apps/support/setup.hpp"

#include <stdexcept>

namespace hesa {

controller::CycleConfig make_cycle_config(const HesaConfig& file, SampleUnits units,
                                          const std::optional<RecordedRanges>& recorded,
                                          std::string* notes) {
  controller::CycleConfig c = file.cycle;
  c.period_s = 1.0 / static_cast<double>(file.control.rate_hz);
  c.wearer_mass_kg = file.wearer.mass_kg;
  c.units = units;
  c.safety = file.safety;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const ImuDeviceConfig& dev = file.devices.device[d];
    c.devices_present[d] = dev.present;
    auto& est = c.estimation.devices[d];
    // The devices section is the one source of ranges and chip-2 mounting.
    est.conversion.accel_range_g = static_cast<double>(dev.accel_range_g);
    est.conversion.gyro_range_dps = static_cast<double>(dev.gyro_range_dps);
    est.fusion.chip2_rotation_xyz_deg = dev.chip2_rotation_xyz_deg;
    est.expected_chips = dev.chips;  // S23: a dual-chip device refuses single-chip samples
    if (recorded && units == SampleUnits::kRaw) {
      if ((recorded->accel_range_g != dev.accel_range_g ||
           recorded->gyro_range_dps != dev.gyro_range_dps) &&
          dev.present && notes != nullptr) {
        *notes += "device " + std::string(kDeviceNames[d]) + ": the log was recorded at ±" +
                  std::to_string(recorded->accel_range_g) + " g / ±" +
                  std::to_string(recorded->gyro_range_dps) +
                  " °/s; using those ranges, not the config's ±" +
                  std::to_string(dev.accel_range_g) + " g / ±" +
                  std::to_string(dev.gyro_range_dps) + " °/s\n";
      }
      est.conversion.accel_range_g = recorded->accel_range_g;
      est.conversion.gyro_range_dps = recorded->gyro_range_dps;
    }
  }
  return c;
}

}  // namespace hesa

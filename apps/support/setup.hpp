// From the device file to the parts: the one place where the sections of HesaConfig are turned
// into the Cycle's config (devices, safety, wearer and control rate included), so every shell
// (run, replay, sim) builds the same controller from the same file.
#pragma once

#include <optional>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "common/imu_sample.hpp"
#include "controller/cycle.hpp"

namespace hesa {

/// Full-scale ranges the samples were recorded with (a raw log's metadata). When given, they
/// override the device file's ranges for conversion; a difference is reported in `notes`.
struct RecordedRanges {
  int accel_range_g = 4;
  int gyro_range_dps = 500;
};

/// Builds the Cycle's config. `notes` receives one line per override worth telling the user.
controller::CycleConfig make_cycle_config(const HesaConfig& file, SampleUnits units,
                                          const std::optional<RecordedRanges>& recorded,
                                          std::string* notes = nullptr);

}  // namespace hesa

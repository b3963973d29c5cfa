// The campaign's storage cases (S38, S32): the recording disk fills up (ENOSPC) or fails
// (EIO) while the simulated wearer walks with assistance, and a recorded raw log with one
// corrupt time stamp is replayed.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "apps/support/campaign.hpp"
#include "apps/support/hesa_config.hpp"
#include "sim/scenario.hpp"

namespace hesa {

inline constexpr const char* kStorageCaseNames[] = {"storage_full", "io_error", "corrupt_time"};

/// Runs the named storage cases (a subset of kStorageCaseNames) at the given onsets (one per
/// gait phase, simulated seconds), adding one row per run to `table` and counting it in `report`.
void run_storage_cases(const HesaConfig& config, const sim::Scenario& scenario, std::uint64_t seed,
                       const std::vector<std::string>& cases, const std::vector<double>& phases,
                       const std::vector<double>& onsets, bool progress, CampaignReport& report,
                       std::ostringstream& table);

}  // namespace hesa

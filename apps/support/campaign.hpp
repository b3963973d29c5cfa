// The fault-injection campaign (`hesa sim --campaign`): every fault kind of SAFETY.md's sensor,
// timing and communication sections, injected at four gait phases of the right leg while the
// simulated wearer walks with assistance; one row per run with detection time, time to zero
// torque, peak torque after onset, latched, restart refused, and PASS/FAIL against SAFETY.md.
#pragma once

#include <cstdint>
#include <string>

#include "apps/support/hesa_config.hpp"

namespace hesa {

struct CampaignOptions {
  std::uint64_t seed = 1;
  std::string kinds;  ///< comma-separated subset of fault kinds; empty = all
  bool progress = true;
};

struct CampaignReport {
  std::string table;  ///< Markdown table, one row per run
  int runs = 0;
  int passed = 0;
  int failed = 0;
};

/// Throws std::runtime_error when the baseline run never reaches assist (nothing to test).
CampaignReport run_campaign(const HesaConfig& config, const CampaignOptions& options);

}  // namespace hesa

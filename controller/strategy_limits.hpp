// The assist strategy's peak torque and its cross-check against the safety limit (SAFETY.md
// S37): strategy peak <= safety.torque_max_nm, with Nm/kg magnitudes scaled by the wearer's
// mass. The one check used at load (apps/support/config_limits.hpp) and on a live parameter
// change (an operator station's new AssistConfig), so both refuse the same values.
#pragma once

#include <string>

#include "controller/assist_strategy.hpp"

namespace hesa::controller {

/// The largest torque magnitude the active strategy of `config` can ask for, in Nm.
struct StrategyPeak {
  double torque_nm = 0.0;
  std::string key;     ///< the assist key that sets it ("assist.hesa_phase.peak_torque"), or ""
  double value = 0.0;  ///< that key's value, in its own unit (torque_unit or Nm)
  std::string unit;    ///< "Nm" or "Nm/kg"
};

/// hesa_phase: peak_torque x (1 + |second_harmonic_ratio|) (the bound of its shape);
/// spline_profile: the larger burst magnitude; delayed_feedback: gain (the torque at
/// |sin q_R - sin q_L| = 1); bench: the bench limit or offset + amplitude, whichever is lower;
/// zero: 0. Nm/kg magnitudes are multiplied by `mass_kg`.
StrategyPeak strategy_peak(const AssistConfig& config, double mass_kg);

/// "" when the active strategy's peak is within `torque_max_nm` (and a bench limit within it),
/// else one message "<key>: <problem>" naming the key, its value, the wearer's mass where it
/// matters, the limit it breaks and what to do. Not rt-safe (builds a string on refusal).
std::string check_strategy_limits(const AssistConfig& config, double mass_kg, double torque_max_nm);

}  // namespace hesa::controller

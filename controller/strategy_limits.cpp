#include "controller/strategy_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hesa::controller {

StrategyPeak strategy_peak(const AssistConfig& c, double mass_kg) {
  const bool per_kg = c.torque_unit == TorqueUnit::kNmPerKg;
  const double scale = TorqueScale(c.torque_unit, mass_kg).nm_per_unit();
  const std::string unit = per_kg ? "Nm/kg" : "Nm";
  switch (c.strategy) {
    case StrategyKind::kZero:
      return {};
    case StrategyKind::kHesaPhase: {
      const auto& h = c.hesa_phase;
      return {h.peak_torque.in_unit * (1.0 + std::abs(h.second_harmonic_ratio)) * scale,
              "assist.hesa_phase.peak_torque", h.peak_torque.in_unit, unit};
    }
    case StrategyKind::kSplineProfile: {
      const auto& s = c.spline_profile;
      const bool flexion = s.flexion_peak_torque.in_unit >= s.extension_peak_torque.in_unit;
      const double v = flexion ? s.flexion_peak_torque.in_unit : s.extension_peak_torque.in_unit;
      return {v * scale,
              flexion ? "assist.spline_profile.flexion_peak_torque"
                      : "assist.spline_profile.extension_peak_torque",
              v, unit};
    }
    case StrategyKind::kDelayedFeedback:
      return {c.delayed_feedback.gain.in_unit * scale, "assist.delayed_feedback.gain",
              c.delayed_feedback.gain.in_unit, unit};
    case StrategyKind::kBench: {
      const auto& b = c.bench;
      const double reach = std::abs(b.offset_nm) + b.amplitude_nm;
      if (reach < b.torque_max_nm)
        return {reach, "assist.bench.amplitude_nm", b.amplitude_nm, "Nm"};
      return {b.torque_max_nm, "assist.bench.torque_max_nm", b.torque_max_nm, "Nm"};
    }
  }
  return {};
}

std::string check_strategy_limits(const AssistConfig& c, double mass_kg, double torque_max_nm) {
  const StrategyPeak peak = strategy_peak(c, mass_kg);
  if (!std::isfinite(peak.torque_nm) || !(peak.torque_nm <= torque_max_nm)) {
    std::ostringstream m;
    m << peak.key << ": " << peak.value << " " << peak.unit;
    if (peak.unit == "Nm/kg") m << " x wearer.mass_kg " << mass_kg << " kg";
    if (peak.key == "assist.hesa_phase.peak_torque" && c.hesa_phase.second_harmonic_ratio != 0.0) {
      m << " x (1 + |assist.hesa_phase.second_harmonic_ratio| "
        << c.hesa_phase.second_harmonic_ratio << ")";
    }
    m << " gives a strategy peak of " << peak.torque_nm
      << " Nm, above safety.torque_max_nm = " << torque_max_nm
      << " Nm (S37: strategy peak <= torque_max_nm): lower " << peak.key;
    return m.str();
  }
  if (c.strategy != StrategyKind::kBench && c.bench_mode && c.bench.torque_max_nm > torque_max_nm) {
    std::ostringstream m;
    m << "assist.bench.torque_max_nm: " << c.bench.torque_max_nm
      << " Nm is above safety.torque_max_nm = " << torque_max_nm
      << " Nm (S37: the bench limit must lie below the safety limit): lower "
         "assist.bench.torque_max_nm";
    return m.str();
  }
  return {};
}

}  // namespace hesa::controller

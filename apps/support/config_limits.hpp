// Cross-checks of a loaded device file (SAFETY.md S37), in one place for every loader path
// (load_hesa_config(), `hesa config check`) and for live parameter changes:
//   - the drive model: safety.torque_max_nm <= the drive's peak torque at the joint (model peak
//     x gear_ratio), measured_torque_factor x torque_max_nm within it (else S2 cannot fire),
//     hip_speed_limit_deg_s within the drive's velocity range at the joint;
//   - each other: sign_check_torque_nm <= torque_max_nm; the active strategy's peak (Nm/kg
//     scaled by wearer.mass_kg) <= torque_max_nm (controller/strategy_limits.hpp);
//   - the shipped defaults (config/hesa.yaml): a safety key looser than its shipped value is
//     refused unless safety.engineering_override gives a reason; then it is accepted, and
//     override_notes() lists it for every shell to print at start and log.
// The first three kinds are never overridable.
#pragma once

#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "controller/assist_strategy.hpp"

namespace hesa {

/// Which way a safety key gets looser (less protective).
enum class Looser { kHigher, kLower };

/// A safety key's value in the shipped config/hesa.yaml and which way is looser.
struct ShippedSafetyValue {
  const char* key;  ///< under safety.
  double value;
  Looser looser;
};

/// Every safety key (safety/safety_config.cpp's describe()) with its shipped value; a test
/// checks it against config/hesa.yaml and the schema.
const std::vector<ShippedSafetyValue>& shipped_safety_values();

/// safety.engineering_override's value for "no override".
inline constexpr const char* kNoEngineeringOverride = "none";
inline bool has_engineering_override(const HesaConfig& config) {
  return config.engineering_override != kNoEngineeringOverride;
}

/// Adds the optional `engineering_override` key to the `safety` section.
void describe_engineering_override(schema::Section& safety, std::string& reason);

/// One safety key looser than shipped.
struct LooserValue {
  std::string key;  ///< "safety.stream_timeout_s"
  double value = 0.0;
  double shipped = 0.0;
};
std::vector<LooserValue> looser_than_shipped(const SafetyConfig& safety);

/// The drive's peak torque at the joint of every present hip (Nm, model peak x gear_ratio),
/// the smallest of them; 0 when no drive is present.
double drive_peak_torque_nm(const HesaConfig& config);

/// All S37 checks on a config loaded from `path`. Throws config::ConfigError (file, line of the
/// key, key) naming the value, the limit it breaks and what to do, for the first violation.
void check_limits(const HesaConfig& config, const std::string& path);

/// The lines to print at the start of a shell and to log when safety.engineering_override is
/// set: the reason and every looser key with its value and shipped value. Empty without one.
std::string override_notes(const HesaConfig& config);

/// A live strategy-parameter change against the same limits as at load (S37): "" when
/// `proposed` may replace the running assist config of `running`, else the refusal.
std::string check_strategy_change(const HesaConfig& running,
                                  const controller::AssistConfig& proposed);

}  // namespace hesa

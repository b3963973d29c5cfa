// OrientationFilterConfig's keys: describe() for the config schema, validate() for the
// constructors of both filter implementations.
#include <stdexcept>
#include <string>

#include "estimation/orientation_filter.hpp"

namespace hesa::estimation {

namespace {

/// The one field list of OrientationFilterConfig: describe() and validate() both read it.
struct RealKey {
  const char* key;
  double OrientationFilterConfig::*member;
  double min;
  double max;
  const char* description;
};

constexpr RealKey kKeys[] = {
    {"accel_time_constant_s", &OrientationFilterConfig::accel_time_constant_s, 0.05, 100.0,
     "tilt correction: time constant of the low-pass on the specific force (inertial frame)"},
    {"accel_trust_time_constant_s", &OrientationFilterConfig::accel_trust_time_constant_s, 0.0,
     10.0, "accel trust: time constant of the low-passed deviation of |a| from 1 g (0: none)"},
    {"accel_trust_attack_time_constant_s",
     &OrientationFilterConfig::accel_trust_attack_time_constant_s, 0.0, 10.0,
     "accel trust: time constant while the deviation rises (an envelope: fast attack)"},
    {"accel_trust_full_m_s2", &OrientationFilterConfig::accel_trust_full_m_s2, 0.0, 50.0,
     "accel trust: low-passed deviation from 1 g below this means full trust"},
    {"accel_trust_zero_m_s2", &OrientationFilterConfig::accel_trust_zero_m_s2, 0.01, 100.0,
     "accel trust: low-passed deviation at or above this means none (linear in between)"},
    {"init_time_s", &OrientationFilterConfig::init_time_s, 0.0, 10.0,
     "initialisation from gravity: the specific force is averaged over this long"},
    {"rest_filter_time_constant_s", &OrientationFilterConfig::rest_filter_time_constant_s, 0.01,
     10.0, "rest detector: time constant of its low-passes"},
    {"rest_gyro_threshold_rad_s", &OrientationFilterConfig::rest_gyro_threshold_rad_s, 0.0001, 1.0,
     "rest detector: RMS gyro deviation from its low-pass below this"},
    {"rest_accel_threshold_m_s2", &OrientationFilterConfig::rest_accel_threshold_m_s2, 0.001, 10.0,
     "rest detector: RMS accel deviation from its low-pass below this"},
    {"rest_gyro_bias_max_rad_s", &OrientationFilterConfig::rest_gyro_bias_max_rad_s, 0.0001, 1.0,
     "rest detector: low-passed gyro (the bias, if at rest) below this on every axis"},
    {"rest_min_time_s", &OrientationFilterConfig::rest_min_time_s, 0.05, 60.0,
     "rest detector: conditions held this long mean rest"},
    {"bias_time_constant_s", &OrientationFilterConfig::bias_time_constant_s, 0.05, 100.0,
     "at rest the gyro bias estimate follows the gyro with this time constant"},
    {"motion_bias_time_constant_s", &OrientationFilterConfig::motion_bias_time_constant_s, 0.0,
     10000.0, "in motion the bias integrates the tilt correction with this time constant (0: off)"},
    {"motion_bias_limit_rad_s", &OrientationFilterConfig::motion_bias_limit_rad_s, 0.0, 1.0,
     "the motion bias estimate stays within this of the last rest estimate, per axis"},
    {"nominal_time_step_s", &OrientationFilterConfig::nominal_time_step_s, 1e-5, 0.1,
     "time step the coefficients are first computed for (others recompute them)"},
    {"max_time_step_s", &OrientationFilterConfig::max_time_step_s, 1e-4, 1.0,
     "a sample whose time step is outside (0, this] is ignored and flagged"},
    {"norm_error_limit", &OrientationFilterConfig::norm_error_limit, 1e-9, 0.5,
     "S24: quaternion norm error that flags the orientation invalid"},
    {"gravity_plausible_deviation_m_s2", &OrientationFilterConfig::gravity_plausible_deviation_m_s2,
     0.1, 9.0, "S24: low-passed specific force further than this from 1 g flags it invalid"},
    {"gyro_saturation_rad_s", &OrientationFilterConfig::gyro_saturation_rad_s, 0.0, 200.0,
     "a gyro axis at or above this is flagged saturated (0: not checked)"},
    {"accel_saturation_m_s2", &OrientationFilterConfig::accel_saturation_m_s2, 0.0, 2000.0,
     "an accel axis at or above this is saturated and not used for tilt (0: not checked)"},
};

}  // namespace

void describe(schema::Section& section, OrientationFilterConfig& config) {
  const OrientationFilterConfig defaults{};
  for (const auto& k : kKeys) {
    section.real(k.key, config.*k.member, k.min, k.max, k.description, defaults.*k.member);
  }
  section.require_less("accel_trust_full_m_s2", "accel_trust_zero_m_s2");
}

void validate(const OrientationFilterConfig& config) {
  for (const auto& k : kKeys) {
    const double v = config.*k.member;
    if (!(v >= k.min && v <= k.max)) {
      throw std::invalid_argument("orientation." + std::string(k.key) + " = " + std::to_string(v) +
                                  " is outside [" + std::to_string(k.min) + ", " +
                                  std::to_string(k.max) + "]; set it within the range");
    }
  }
  if (!(config.accel_trust_full_m_s2 < config.accel_trust_zero_m_s2)) {
    throw std::invalid_argument(
        "orientation.accel_trust_full_m_s2 must be below orientation.accel_trust_zero_m_s2");
  }
}

}  // namespace hesa::estimation

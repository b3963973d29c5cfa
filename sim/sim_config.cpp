#include "sim/sim_config.hpp"

namespace hesa::sim {

void describe(schema::Section& s, GeneratorConfig& c) {
  s.real("rate_hz", c.rate_hz, 50.0, 2000.0, "device sample rate = wearer tick rate", 500.0);
  SensorModelConfig& m = c.sensors;
  schema::Section& sensors = s.section("sensors", "simulated yIMU error model (docs/simulator.md)");
  sensors.real("accel_range_g", m.accel_range_g, 2.0, 16.0, "accelerometer full scale (2, 4, 8, 16)",
               4.0);
  sensors.real("gyro_range_dps", m.gyro_range_dps, 250.0, 2000.0,
               "gyroscope full scale (250, 500, 1000, 2000)", 500.0);
  sensors.boolean("dual_chip", m.dual_chip, "two opposed chips per device", true);
  sensors.real("common_mode_share", m.common_mode_share, 0.0, 1.0,
               "share of each error common to both chips' own axes", 0.4);
  sensors.real("markov_reference_rate_hz", m.markov_reference_rate_hz, 1.0, 10000.0,
               "rate at which the Table 2.11 Markov phi and sigma2 are given", 100.0);
  sensors.real("mounting_error_max_deg", m.mounting_error_max_deg, 0.0, 45.0,
               "chip 1 to segment: random axis, angle up to this", 0.0);
  sensors.real("chip2_misalignment_max_deg", m.chip2_misalignment_max_deg, 0.0, 10.0,
               "chip 2 misalignment on top of 180 deg about chip 1's x", 0.5);
  sensors.real("ambient_temperature_c", m.ambient_temperature_c, -20.0, 60.0,
               "device temperature at the start", 25.0);
  sensors.real("warm_up_c", m.warm_up_c, 0.0, 40.0, "device temperature rise", 0.0);
  sensors.real("warm_up_time_constant_s", m.warm_up_time_constant_s, 1.0, 36000.0,
               "time constant of the temperature rise", 600.0);
  sensors.real("temperature_slope_spread", m.temperature_slope_spread, 0.0, 1.0,
               "per device, Table 2.2 slopes times uniform [1 - s, 1 + s]", 0.5);
  sensors.real("timestamp_jitter_std_us", m.timestamp_jitter_std_us, 0.0, 300.0,
               "stamp jitter (clamped to 3 sigma)", 20.0);
  sensors.real("device_stagger_us", m.device_stagger_us, 0.0, 500.0,
               "device i is stamped i times this after the tick", 150.0);
  sensors.real("sample_loss_probability", m.sample_loss_probability, 0.0, 0.5,
               "probability that a device sample is lost", 0.0);
  sensors.real("sample_loss_burst_mean", m.sample_loss_burst_mean, 1.0, 1000.0,
               "mean length of a loss burst, samples", 1.0);
  HipPlantConfig& p = c.wearer.hip_plant;
  schema::Section& plant = s.section("hip_plant", "wearer's thigh as a spring-damper (closed loop)");
  plant.boolean("enabled", p.enabled, "exoskeleton torque deflects the thigh", false);
  plant.real("stiffness_nm_per_rad", p.stiffness_nm_per_rad, 1.0, 5000.0,
             "how firmly the wearer holds the intended hip angle", 150.0);
  plant.real("damping_nm_s_per_rad", p.damping_nm_s_per_rad, 0.0, 500.0, "damping of the deflection",
             10.0);
  plant.real("thigh_inertia_kg_m2", p.thigh_inertia_kg_m2, 0.01, 5.0, "leg inertia about the hip",
             0.35);
}

}  // namespace hesa::sim

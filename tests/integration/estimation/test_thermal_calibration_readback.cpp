// The controller applies the thermal calibration from each chip's own temperature sensor.
// devices.<name>.calibration_file names the CALIB.yaml of `hesa calibrate --thermal` (relative to
// the device file); load_hesa_config() reads it strictly and the DeviceEstimator subtracts the
// polynomial each sample at the chip's temperature.
//
// End to end: the generator's static_thermal_ramp (20 min on a table, warming 22 -> ~46 degC,
// seed 7) -> raw log -> run_thermal_calibration -> CALIB.yaml; a device file naming it; a
// second, different log of the same devices (same seed: same biases and slopes) warming on a
// table 24 -> ~38 degC is replayed through the DeviceEstimator exactly as the controller builds
// it (load_hesa_config -> make_cycle_config), with and without the calibration file. Standing
// calibration over the first 10 s, as in the controller. Bias error at the end of the warm-up
// (mean of the last 60 s, fused device axes): the gyro against 0 (the table does not turn), and
// the temperature's share of gyro and accel: the difference to the same log (same seed: same
// noise and drift) at constant temperature. The accelerometer's share is also checked with a
// drift-free calibration ramp and against the ramp drift's own fit (see the test's comment).
// The refusals of bad calibration files: test_thermal_calibration_refusals.cpp.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "apps/support/setup.hpp"
#include "apps/support/thermal_calibration.hpp"
#include "common/units.hpp"
#include "config/config_error.hpp"
#include "drivers/log/raw_log.hpp"
#include "estimation/device_estimator.hpp"
#include "estimation/mpu6050_converter.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"
#include "tests/integration/estimation/thermal_readback_support.hpp"

namespace hesa {
namespace {

namespace fs = std::filesystem;
using test::device_file_with;
using test::read_text;
using test::temp_dir;
using test::write_text;

constexpr std::uint64_t kSeed = 7;

/// The generator's Markov drift (truth) of each torso chip at each sample of a log, at the
/// temperature the chip's sensor reported (the regressor of the fit); gyro and accel.
using ChipDrift = std::array<std::vector<estimation::ThermalPoint>, estimation::kChipCount>;

/// Torso samples of a generated scenario, written as raw-log v1. `with_drift = false` sets the
/// Markov variances to 0 and nothing else changes: the generator draws the same random numbers
/// (a process of variance 0 still consumes its draws), so the log has the same white noise,
/// static biases, slopes and temperatures. `drift`, when given, receives the Markov truth.
void write_generated_log(const std::string& scenario_text, const fs::path& path,
                         bool with_drift = true, ChipDrift* drift = nullptr) {
  sim::GeneratorConfig config;
  config.rate_hz = 200.0;
  if (!with_drift) {
    for (auto* e : {&config.sensors.chip1, &config.sensors.chip2}) {
      e->accel_markov_sigma2_m2_s4 = {0.0, 0.0, 0.0};
      e->gyro_markov_sigma2_dps2 = {0.0, 0.0, 0.0};
    }
  }
  const estimation::Mpu6050Converter converter({});
  std::vector<DeviceSample> samples;
  sim::Generator gen(config, sim::parse_scenario(scenario_text, path.string()), kSeed);
  while (!gen.done()) {
    const sim::TickSamples& tick = gen.step();
    for (std::size_t i = 0; i < tick.count; ++i) {
      const DeviceSample& s = tick.samples[i];
      if (s.device != DeviceId::kTorso) continue;
      samples.push_back(s);
      if (drift == nullptr) continue;
      for (std::size_t c = 0; c < estimation::kChipCount; ++c) {
        const auto& e = gen.sensor(DeviceId::kTorso).errors(static_cast<int>(c) + 1);
        const double t_c =
            converter.convert(c == 0 ? s.chip1 : s.chip2, SampleUnits::kRaw).si.temperature_c;
        (*drift)[c].push_back({t_c, e.accel_markov_m_s2, e.gyro_markov_rad_s});
      }
    }
  }
  log::RawLogWriterConfig wc;
  wc.units = SampleUnits::kRaw;
  wc.accel_range_g = static_cast<int>(config.sensors.accel_range_g);
  wc.gyro_range_dps = static_cast<int>(config.sensors.gyro_range_dps);
  log::write_raw_log(path.string(), wc, samples);
}

/// Means of the fused, compensated measurement over the last 60 s of a log (device axes).
struct TailMeans {
  Vec3 gyro_rad_s = Vec3::Zero();
  Vec3 accel_m_s2 = Vec3::Zero();
};

TailMeans replay_tail_means(const fs::path& device_file, const fs::path& log_path) {
  const HesaConfig file = load_hesa_config(device_file.string());
  const controller::CycleConfig cycle =
      make_cycle_config(file, SampleUnits::kRaw, RecordedRanges{4, 500});
  const std::size_t d = index(DeviceId::kTorso);
  auto est = std::make_unique<estimation::DeviceEstimator>(cycle.estimation.devices[d],
                                                           cycle.calibration[d]);
  log::RawLogReader reader;
  reader.open(log_path.string());
  DeviceSample s;
  bool calibrated = false;
  std::int64_t t0 = -1, last = 0;
  std::vector<std::pair<std::int64_t, estimation::ImuSi>> samples;
  est->begin_calibration();
  while (reader.next(s)) {
    if (t0 < 0) t0 = s.stamp_ns;
    EXPECT_TRUE(est->update(s, SampleUnits::kRaw));
    EXPECT_FALSE(est->state().flags.test(estimation::DeviceFlag::kNoTemperature));
    if (!calibrated && ns_to_s(s.stamp_ns - t0) >= 10.0) {
      EXPECT_TRUE(est->finish_calibration());
      calibrated = true;
    }
    samples.emplace_back(s.stamp_ns, est->state().measurement);
    last = s.stamp_ns;
  }
  EXPECT_TRUE(calibrated);
  TailMeans m;
  double n = 0;
  for (const auto& [t, x] : samples) {
    if (t < last - 60'000'000'000LL) continue;
    m.gyro_rad_s += x.gyro_rad_s;
    m.accel_m_s2 += x.accel_m_s2;
    n += 1;
  }
  m.gyro_rad_s /= n;
  m.accel_m_s2 /= n;
  return m;
}

/// Standard error of a fitted cubic's change from t_from_c to t_to_c when the fitted data carry
/// white noise of std sigma: sigma·sqrt(dᵀ(ΦᵀΦ)⁻¹d), Φ the regressors of fit_chip_thermal at the
/// fitted temperatures, d the difference of the regressor rows at the two temperatures.
double white_noise_change_se(const std::vector<estimation::ThermalPoint>& points,
                             double reference_c, double sigma, double t_from_c, double t_to_c) {
  auto row = [&](double t_c) {
    const double s = (t_c - reference_c) / 10.0;  // fit_chip_thermal's scaled regressor
    return Eigen::Vector4d(s * s * s, s * s, s, 1.0);
  };
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  for (const auto& p : points)
    ata.noalias() += row(p.temperature_c) * row(p.temperature_c).transpose();
  const Eigen::Vector4d d = row(t_to_c) - row(t_from_c);
  return sigma * std::sqrt(d.dot(ata.ldlt().solve(d)));
}

/// A static log of the torso on a table for 10 min, ambient 24 degC, warming by `warm_up_c`.
std::string static_log_scenario(double warm_up_c) {
  return "name static_warming\noption warm_up_c=" + std::to_string(warm_up_c) +
         " warm_up_time_constant_s=150 ambient_c=24 mounting_error_max_deg=0\n"
         "stand duration_s=600 sway=0\n";
}

// The accelerometer's temperature slopes are small beside its Markov drift (Table 2.11 at the
// generator's 100 Hz reference rate: z drifts with a stationary 31 mm/s^2 and a 50 s correlation
// time), and on a single ramp the temperature is a monotone function of time, so the fit cannot
// tell a slow drift from a temperature effect: it takes the ramp's drift realisation into the
// polynomial. The test therefore shows two things: with the drift of the calibration log set to
// 0 (same seed: the same log otherwise) the tool and the controller remove the accelerometer's
// temperature effect to the model's accuracy; and with the drift, what remains is the drift's
// own fit (least squares is linear: fit(log) = fit(log without drift) + fit(drift)), predicted
// from the generator's drift truth.
TEST(ThermalCalibrationReadback, FittedFileReducesTheBiasErrorOfAWarmingDevice) {
  const fs::path dir = temp_dir();
  const fs::path ramp = dir / "ramp.csv", calib = dir / "calib.yaml";
  const fs::path ramp_free = dir / "ramp_no_drift.csv", calib_free = dir / "calib_no_drift.yaml";
  const fs::path warm = dir / "warm.csv", cold = dir / "cold.csv";
  ChipDrift ramp_drift;
  write_generated_log(*sim::preset_text("static_thermal_ramp"), ramp, true, &ramp_drift);
  write_generated_log(*sim::preset_text("static_thermal_ramp"), ramp_free, false);
  app::ThermalCalibrationOptions o;
  o.input = ramp.string();
  o.output = calib.string();
  const auto fit = app::run_thermal_calibration(o);
  ASSERT_EQ(fit.devices.size(), 1u);
  const std::string report = app::thermal_report(fit);
  std::printf("%s", report.c_str());
  // The report shows the drift: the accel z residual's means over 12-s blocks are ~8x what
  // white noise gives (22 / 2.8 mm/s^2, chip 1), and z is flagged.
  EXPECT_GT(fit.devices[0].fits[0].channels[2].slow_residual_rms,
            3.0 * fit.devices[0].fits[0].channels[2].slow_residual_white);
  // Flagged in the report: accel z of both chips; no gyro (its drift decorrelates in ~3 s).
  std::istringstream lines(report);
  int accel_z_flagged = 0, gyro_flagged = 0;
  for (std::string line; std::getline(lines, line);) {
    const bool flagged = line.find("<- slow residual") != std::string::npos;
    if (line.rfind("  accel_z", 0) == 0) accel_z_flagged += flagged ? 1 : 0;
    if (line.rfind("  gyro", 0) == 0) gyro_flagged += flagged ? 1 : 0;
  }
  EXPECT_EQ(accel_z_flagged, 2) << report;
  EXPECT_EQ(gyro_flagged, 0) << report;
  o.input = ramp_free.string();
  o.output = calib_free.string();
  const auto fit_free = app::run_thermal_calibration(o);
  ASSERT_EQ(fit_free.devices.size(), 1u);

  // The same seed and scenario length give the same noise and drift realisations, so the
  // difference between the warming log and one at constant temperature is the temperature's
  // effect alone (what the calibration is for), free of the Markov drift of the read-back logs.
  write_generated_log(static_log_scenario(15.0), warm);
  write_generated_log(static_log_scenario(0.0), cold);
  write_text(dir / "with.yaml", device_file_with("    calibration_file: calib.yaml\n"));
  write_text(dir / "with_no_drift.yaml",
             device_file_with("    calibration_file: calib_no_drift.yaml\n"));
  write_text(dir / "without.yaml", device_file_with(""));

  // The relative path resolves next to the device file, and the coefficients arrive.
  const HesaConfig with_file = load_hesa_config((dir / "with.yaml").string());
  const auto& thermal = with_file.cycle.calibration[index(DeviceId::kTorso)].thermal;
  EXPECT_TRUE(thermal.enabled);
  EXPECT_EQ(thermal.chips[1].channels[3].c[2],
            fit.devices[0].fits[1].coefficients.channels[3].c[2]);
  EXPECT_FALSE(with_file.cycle.calibration[index(DeviceId::kThighLeft)].thermal.enabled);

  struct Errors {
    double gyro_bias_rad_s;     ///< |mean gyro| of the warm log (truth: 0)
    double gyro_thermal_rad_s;  ///< |warm - constant-temperature|, gyro
    Vec3 accel_thermal_m_s2;    ///< warm - constant-temperature, accel
  };
  auto errors = [&](const char* config) {
    const TailMeans w = replay_tail_means(dir / config, warm);
    const TailMeans c = replay_tail_means(dir / config, cold);
    const Vec3 a = w.accel_m_s2 - c.accel_m_s2;
    std::printf("%s: temperature's share of the accel, x y z: %.1f %.1f %.1f mm/s^2\n", config,
                1e3 * a.x(), 1e3 * a.y(), 1e3 * a.z());
    return Errors{w.gyro_rad_s.norm(), (w.gyro_rad_s - c.gyro_rad_s).norm(), a};
  };
  const Errors without = errors("without.yaml");
  const Errors with = errors("with.yaml");
  const Errors with_free = errors("with_no_drift.yaml");

  // The drift's share of the fit: the tool's fit of the ramp's Markov truth alone, at the same
  // temperatures, written as a calibration file and replayed through the same controller path
  // (so the standing calibration treats it as it treats the real file: it re-measures only the
  // bias component along gravity, chip y here; x and z keep the thermal model's offset).
  estimation::ThermalModelConfig drift_cfg;
  drift_cfg.enabled = true;
  drift_cfg.reference_temperature_c = o.reference_temperature_c;
  for (std::size_t c = 0; c < estimation::kChipCount; ++c) {
    drift_cfg.chips[c] =
        estimation::fit_chip_thermal(ramp_drift[c], o.reference_temperature_c, o.min_span_c)
            .coefficients;
  }
  write_text(dir / "calib_drift_only.yaml",
             "torso:\n" + estimation::emit_thermal_yaml(drift_cfg, nullptr, 2, "  "));
  write_text(dir / "with_drift_only.yaml",
             device_file_with("    calibration_file: calib_drift_only.yaml\n"));
  const Errors drift_only = errors("with_drift_only.yaml");
  const Vec3 drift_share = drift_only.accel_thermal_m_s2 - without.accel_thermal_m_s2;
  const Vec3 predicted = with_free.accel_thermal_m_s2 + drift_share;

  std::printf(
      "after warming 24 -> 38 degC (mean of the last 60 s), without / with the calibration "
      "(drift-free ramp):\n"
      "  gyro bias %.3f / %.3f (%.3f) mrad/s; temperature's share: gyro %.3f / %.3f (%.3f) "
      "mrad/s, accel %.2f / %.2f (%.2f) mm/s^2\n"
      "  drift of the ramp through its fit, x y z: %.1f %.1f %.1f mm/s^2; predicted share with "
      "the file: %.1f %.1f %.1f mm/s^2\n",
      1e3 * without.gyro_bias_rad_s, 1e3 * with.gyro_bias_rad_s, 1e3 * with_free.gyro_bias_rad_s,
      1e3 * without.gyro_thermal_rad_s, 1e3 * with.gyro_thermal_rad_s,
      1e3 * with_free.gyro_thermal_rad_s, 1e3 * without.accel_thermal_m_s2.norm(),
      1e3 * with.accel_thermal_m_s2.norm(), 1e3 * with_free.accel_thermal_m_s2.norm(),
      1e3 * drift_share.x(), 1e3 * drift_share.y(), 1e3 * drift_share.z(), 1e3 * predicted.x(),
      1e3 * predicted.y(), 1e3 * predicted.z());
  // The uncompensated log must drift (the generator's Table 2.2 slopes over 14 degC) ...
  EXPECT_GT(without.gyro_thermal_rad_s, 5e-3);
  EXPECT_GT(without.accel_thermal_m_s2.norm(), 20e-3);
  // ... and the calibration must remove most of the gyro's.
  EXPECT_LT(with.gyro_bias_rad_s, 0.2 * without.gyro_bias_rad_s);
  EXPECT_LT(with.gyro_thermal_rad_s, 0.2 * without.gyro_thermal_rad_s);
  // What the model can achieve: fitted on a drift-free ramp, the fused accelerometer share is
  // limited by the ramp's white noise through the fit (per chip and axis: the residual rms
  // through white_noise_change_se, between the cold log's 24 degC and the warm log's tail,
  // 24 + 15(1 - e^(-570/150)) = 38.7 degC; fused: half the root sum of squares of the chips).
  const double t_tail_c = 24.0 + 15.0 * (1.0 - std::exp(-570.0 / 150.0));
  for (int i = 0; i < 3; ++i) {
    double var = 0.0;
    for (std::size_t c = 0; c < estimation::kChipCount; ++c) {
      const double se = white_noise_change_se(
          ramp_drift[c], o.reference_temperature_c,
          fit_free.devices[0].fits[c].channels[static_cast<std::size_t>(i)].rms_residual, 24.0,
          t_tail_c);
      var += 0.25 * se * se;
    }
    const double se_fused = std::sqrt(var);
    std::printf(
        "accel %c: drift-free share %.3f mm/s^2, white-noise standard error %.3f mm/s^2; "
        "with the file %.3f, predicted %.3f mm/s^2\n",
        "xyz"[i], 1e3 * with_free.accel_thermal_m_s2[i], 1e3 * se_fused,
        1e3 * with.accel_thermal_m_s2[i], 1e3 * predicted[i]);
    // Measured (seed 7): x 0.02, y 0.03, z 0.18 mm/s^2 against a standard error of 1.1, 1.1,
    // 0.8 (seeds 8-10 give per-chip errors of about that size). A sign, axis, frame or unit
    // error in the fit, the file or its application would leave most of the 5-37 mm/s^2.
    EXPECT_LT(std::abs(with_free.accel_thermal_m_s2[i]), 4.0 * se_fused) << "axis " << i;
    // With the drift, what remains is the drift's own fit: the same white noise, so only the
    // register rounding differs between the two ramps (1 LSB = 1.2 mm/s^2, 0.35 rms per sample,
    // about 0.003 mm/s^2 through the fit). Measured: within 0.001 mm/s^2 on every axis.
    EXPECT_NEAR(with.accel_thermal_m_s2[i], predicted[i], 0.05e-3) << "axis " << i;
  }
  // The file from the real (drifting) ramp still helps on this seed (42.5 -> 34.4 mm/s^2): y is
  // corrected (-20.2 -> -0.9), z keeps the ramp's drift (-37.1 -> -32.9), x gains some (4.9 ->
  // 9.9). The Markov drift limits a single-ramp accel fit on z over 24 -> 38 degC to about
  // +-30 mm/s^2 (1 sigma) per chip, +-16 fused; see docs/estimation.md.
  EXPECT_LT(with.accel_thermal_m_s2.norm(), without.accel_thermal_m_s2.norm());
}

/// A calibration file of the torso (or `device`), two chips, from the emitter.
}  // namespace
}  // namespace hesa

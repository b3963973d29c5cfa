#include "apps/support/thermal_calibration.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "apps/support/output_files.hpp"
#include "drivers/log/raw_log.hpp"
#include "estimation/mpu6050_converter.hpp"
#include "estimation/rest_detector.hpp"

namespace hesa::app {

ThermalCalibrationResult run_thermal_calibration(const ThermalCalibrationOptions& o) {
  log::RawLogReader reader;
  const log::RawLogHeader& header = reader.open(o.input);
  estimation::Mpu6050ConverterConfig conv_cfg;
  if (header.units == SampleUnits::kRaw) {
    conv_cfg.accel_range_g = static_cast<double>(*header.accel_range_g);
    conv_cfg.gyro_range_dps = static_cast<double>(*header.gyro_range_dps);
  }
  const estimation::Mpu6050Converter converter(conv_cfg);

  std::array<std::array<std::vector<estimation::ThermalPoint>, estimation::kChipCount>,
             kDeviceCount>
      points;
  std::array<bool, kDeviceCount> seen{};
  std::array<bool, kDeviceCount> dual{};
  std::array<std::size_t, kDeviceCount> moving{};
  std::array<std::int64_t, kDeviceCount> last_ns{};
  std::array<estimation::RestDetector, kDeviceCount> rest{
      estimation::RestDetector({}), estimation::RestDetector({}), estimation::RestDetector({})};
  DeviceSample s;
  while (reader.next(s)) {
    const std::size_t d = index(s.device);
    const double dt = seen[d] && s.stamp_ns > last_ns[d]
                          ? static_cast<double>(s.stamp_ns - last_ns[d]) * 1e-9
                          : 0.005;
    last_ns[d] = s.stamp_ns;
    if (seen[d] && dual[d] != s.has_chip2) {
      throw std::runtime_error(o.input + " line " + std::to_string(reader.line_number()) +
                               ": device " + std::string(device_name(s.device)) +
                               " changes between one and two chips");
    }
    seen[d] = true;
    dual[d] = s.has_chip2;
    const std::size_t chips = s.has_chip2 ? 2 : 1;
    for (std::size_t c = 0; c < chips; ++c) {
      const auto x = converter.convert(c == 0 ? s.chip1 : s.chip2, header.units);
      if (!x.finite || !x.temperature_valid) {
        throw std::runtime_error(o.input + " line " + std::to_string(reader.line_number()) +
                                 ": chip " + std::to_string(c + 1) +
                                 " has a missing or non-finite value; a thermal log needs "
                                 "every accelerometer, gyroscope and temperature value");
      }
      if (c == 0) {
        rest[d].update(x.si, dt);
        if (rest[d].state().initialised && rest[d].state().still_time_s == 0.0) ++moving[d];
      }
      points[d][c].push_back({x.si.temperature_c, x.si.accel_m_s2, x.si.gyro_rad_s});
    }
  }
  ThermalCalibrationResult result;
  std::string yaml;
  yaml += "# hesa calibration v1: temperature compensation (thesis eq. 2.4)\n";
  yaml += "# written by: hesa calibrate --thermal " + o.input + "\n";
  yaml += "# offset(T) = c1 t^3 + c2 t^2 + c3 t + c4 with t = T - reference_temperature_c;\n";
  yaml += "# accel in m/s^2, gyro in rad/s. Accel c4 = 0: the standing calibration measures it.\n";
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    if (!seen[d]) continue;
    const std::size_t n = points[d][0].size();
    const double share = n ? static_cast<double>(moving[d]) / static_cast<double>(n) : 0.0;
    if (share > o.max_moving_share) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "%s: device %s moved in %.1f %% of its samples (limit %.1f %%); a thermal "
                    "calibration needs a static log: keep the device still while it warms up",
                    o.input.c_str(), std::string(kDeviceNames[d]).c_str(), 100.0 * share,
                    100.0 * o.max_moving_share);
      throw std::runtime_error(buf);
    }
    DeviceThermalResult r;
    r.device = static_cast<DeviceId>(d);
    r.chip_count = dual[d] ? 2 : 1;
    r.moving_samples = moving[d];
    estimation::ThermalModelConfig cfg;
    cfg.enabled = true;
    cfg.reference_temperature_c = o.reference_temperature_c;
    for (std::size_t c = 0; c < r.chip_count; ++c) {
      try {
        r.fits[c] =
            estimation::fit_chip_thermal(points[d][c], o.reference_temperature_c, o.min_span_c);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(o.input + ": device " + std::string(kDeviceNames[d]) + " chip " +
                                 std::to_string(c + 1) + ": " + e.what());
      }
      cfg.chips[c] = r.fits[c].coefficients;
    }
    yaml += std::string(kDeviceNames[d]) + ":\n";
    yaml += estimation::emit_thermal_yaml(cfg, &r.fits, r.chip_count, "  ");
    result.devices.push_back(r);
  }
  if (result.devices.empty()) throw std::runtime_error(o.input + ": no samples");
  AtomicOutput out(o.output);  // complete or not at all
  out.stream() << yaml;
  out.commit();
  result.yaml = std::move(yaml);
  return result;
}

std::string thermal_report(const ThermalCalibrationResult& result) {
  // Slow residual above this many times its white-noise value: flagged. For white noise the rms
  // of 100 block means stays within about +-15 % (1 sigma 7 %) of its expectation.
  constexpr double kSlowResidualWarnRatio = 3.0;
  std::string s;
  char buf[320];
  for (const auto& d : result.devices) {
    for (std::size_t c = 0; c < d.chip_count; ++c) {
      const auto& f = d.fits[c];
      std::snprintf(buf, sizeof buf, "%s chip %zu: %zu samples, %.2f..%.2f degC\n",
                    std::string(device_name(d.device)).c_str(), c + 1, f.sample_count,
                    f.coefficients.temperature_min_c, f.coefficients.temperature_max_c);
      s += buf;
      for (std::size_t ch = 0; ch < estimation::kChannelCount; ++ch) {
        const char* unit = ch < 3 ? "m/s^2" : "rad/s";
        const auto& r = f.channels[ch];
        std::snprintf(buf, sizeof buf,
                      "  %-7s residual rms %.3g %s, max %.3g %s (std before the fit %.3g); "
                      "slow %.3g (white noise alone %.3g)%s\n",
                      estimation::kChannelNames[ch], r.rms_residual, unit, r.max_abs_residual, unit,
                      r.raw_std, r.slow_residual_rms, r.slow_residual_white,
                      r.slow_residual_rms > kSlowResidualWarnRatio * r.slow_residual_white
                          ? "  <- slow residual (drift?): offsets uncertain by the order of it"
                          : "");
        s += buf;
      }
    }
  }
  return s;
}

}  // namespace hesa::app

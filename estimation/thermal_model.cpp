#include "estimation/thermal_model.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hesa::estimation {

namespace {

const char* coefficient_unit(std::size_t channel, std::size_t k) {
  static constexpr std::array<const char*, 4> accel = {"m/s^2 per degC^3", "m/s^2 per degC^2",
                                                       "m/s^2 per degC", "m/s^2"};
  static constexpr std::array<const char*, 4> gyro = {"rad/s per degC^3", "rad/s per degC^2",
                                                      "rad/s per degC", "rad/s"};
  return channel < 3 ? accel[k] : gyro[k];
}

double channel_value(const ThermalPoint& p, std::size_t ch) {
  return ch < 3 ? p.accel_m_s2[static_cast<Eigen::Index>(ch)]
                : p.gyro_rad_s[static_cast<Eigen::Index>(ch - 3)];
}

}  // namespace

void describe(schema::Section& s, ThermalModelConfig& c) {
  s.boolean("enabled", c.enabled, "apply the temperature polynomial (thesis eq. 2.4)", false);
  s.real("reference_temperature_c", c.reference_temperature_c, -40.0, 85.0,
         "temperature t = T - reference is measured from", 25.0);
  for (std::size_t chip = 0; chip < kChipCount; ++chip) {
    auto& cs = s.section(chip == 0 ? "chip1" : "chip2",
                         "polynomial of this chip (offset = c1 t^3 + c2 t^2 + c3 t + c4)");
    auto& cc = c.chips[chip];
    cs.real("temperature_min_c", cc.temperature_min_c, -40.0, 85.0,
            "lowest fitted temperature; below it the polynomial is held", -40.0);
    cs.real("temperature_max_c", cc.temperature_max_c, -40.0, 85.0,
            "highest fitted temperature; above it the polynomial is held", 85.0);
    cs.require_less("temperature_min_c", "temperature_max_c");
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      for (std::size_t k = 0; k < 4; ++k) {
        const std::string key = std::string(kChannelNames[ch]) + "_c" + std::to_string(k + 1);
        cs.real(
            key, cc.channels[ch].c[k], -1e3, 1e3,
            std::string("coefficient C") + std::to_string(k + 1) + ", " + coefficient_unit(ch, k),
            0.0);
      }
    }
  }
}

ThermalModel::ThermalModel(const ThermalModelConfig& config) : config_(config) {
  for (std::size_t chip = 0; chip < kChipCount; ++chip) {
    const auto& cc = config_.chips[chip];
    if (!(cc.temperature_min_c < cc.temperature_max_c)) {
      throw std::invalid_argument("thermal.chip" + std::to_string(chip + 1) +
                                  ".temperature_min_c must be below temperature_max_c");
    }
    for (std::size_t k = 0; k < 4; ++k) {
      for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
        coefficients_[chip][k][static_cast<Eigen::Index>(ch)] = cc.channels[ch].c[k];
      }
    }
  }
}

// rt-safe
double ThermalModel::offset(std::size_t chip, std::size_t channel,
                            double temperature_c) const noexcept {
  if (!config_.enabled || chip >= kChipCount || channel >= kChannelCount) return 0.0;
  const auto& cc = config_.chips[chip];
  if (!std::isfinite(temperature_c)) return 0.0;
  const double t = std::clamp(temperature_c, cc.temperature_min_c, cc.temperature_max_c) -
                   config_.reference_temperature_c;
  return cc.channels[channel].evaluate(t);
}

ChipThermalFit fit_chip_thermal(std::span<const ThermalPoint> points,
                                double reference_temperature_c, double min_span_c) {
  if (points.size() < 100) {
    throw std::invalid_argument("thermal fit: " + std::to_string(points.size()) +
                                " samples; record at least 100 static samples over the ramp");
  }
  double tmin = points.front().temperature_c;
  double tmax = tmin;
  for (const auto& p : points) {
    if (!std::isfinite(p.temperature_c) || !p.accel_m_s2.allFinite() || !p.gyro_rad_s.allFinite()) {
      throw std::invalid_argument("thermal fit: non-finite sample; clean the log first");
    }
    tmin = std::min(tmin, p.temperature_c);
    tmax = std::max(tmax, p.temperature_c);
  }
  if (tmax - tmin < min_span_c) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "thermal fit: temperature spans only %.2f degC (%.2f..%.2f); a cubic needs a "
                  "ramp of at least %.1f degC: warm the device up during the recording",
                  tmax - tmin, tmin, tmax, min_span_c);
    throw std::invalid_argument(buf);
  }
  // Scaled regressor s = t / 10 keeps the 4x4 normal matrix conditioned.
  constexpr double kScale = 10.0;
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 6> aty = Eigen::Matrix<double, 4, 6>::Zero();
  std::array<double, kChannelCount> sum{}, sum2{};
  for (const auto& p : points) {
    const double s = (p.temperature_c - reference_temperature_c) / kScale;
    const Eigen::Vector4d phi(s * s * s, s * s, s, 1.0);
    ata.noalias() += phi * phi.transpose();
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      const double y = channel_value(p, ch);
      aty.col(static_cast<Eigen::Index>(ch)) += phi * y;
      sum[ch] += y;
      sum2[ch] += y * y;
    }
  }
  const Eigen::Matrix<double, 4, 6> k = ata.ldlt().solve(aty);
  ChipThermalFit fit;
  fit.sample_count = points.size();
  fit.coefficients.temperature_min_c = tmin;
  fit.coefficients.temperature_max_c = tmax;
  const double n = static_cast<double>(points.size());
  for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
    auto& poly = fit.coefficients.channels[ch];
    const auto col = static_cast<Eigen::Index>(ch);
    poly.c = {k(0, col) / (kScale * kScale * kScale), k(1, col) / (kScale * kScale),
              k(2, col) / kScale, k(3, col)};
    const double mean = sum[ch] / n;
    fit.channels[ch].raw_std = std::sqrt(std::max(0.0, sum2[ch] / n - mean * mean));
  }
  // Residuals (second pass; before zeroing the accelerometer C4), and their means over
  // kThermalFitBlocks blocks of consecutive points (the last block takes the remainder).
  const std::size_t block = points.size() / kThermalFitBlocks;
  std::array<double, kChannelCount> ss{}, mx{}, block_sum{}, block_ss{};
  std::size_t in_block = 0, blocks = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const double t = p.temperature_c - reference_temperature_c;
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      const double r = channel_value(p, ch) - fit.coefficients.channels[ch].evaluate(t);
      ss[ch] += r * r;
      mx[ch] = std::max(mx[ch], std::abs(r));
      block_sum[ch] += r;
    }
    if (++in_block == block && blocks + 1 < kThermalFitBlocks) {
      for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
        const double mean_r = block_sum[ch] / static_cast<double>(in_block);
        block_ss[ch] += mean_r * mean_r;
        block_sum[ch] = 0.0;
      }
      in_block = 0;
      ++blocks;
    }
  }
  const double last_block = static_cast<double>(in_block);
  for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
    const double mean_r = block_sum[ch] / last_block;
    block_ss[ch] += mean_r * mean_r;
  }
  ++blocks;
  for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
    fit.channels[ch].rms_residual = std::sqrt(ss[ch] / n);
    fit.channels[ch].max_abs_residual = mx[ch];
    fit.channels[ch].slow_residual_rms = std::sqrt(block_ss[ch] / static_cast<double>(blocks));
    fit.channels[ch].slow_residual_white =
        fit.channels[ch].rms_residual / std::sqrt(static_cast<double>(block));
  }
  for (std::size_t ch = 0; ch < 3; ++ch) fit.coefficients.channels[ch].c[3] = 0.0;
  return fit;
}

std::string emit_thermal_yaml(const ThermalModelConfig& c,
                              const std::array<ChipThermalFit, kChipCount>* fits,
                              std::size_t chip_count, const std::string& indent) {
  std::string out;
  char buf[256];
  const std::string i1 = indent + "  ";
  const std::string i2 = indent + "    ";
  out += indent + "thermal:\n";
  out += i1 + "enabled: " + (c.enabled ? "true" : "false") + "\n";
  std::snprintf(buf, sizeof buf, "reference_temperature_c: %.17g\n", c.reference_temperature_c);
  out += i1 + buf;
  for (std::size_t chip = 0; chip < chip_count && chip < kChipCount; ++chip) {
    const auto& cc = c.chips[chip];
    out += i1 + (chip == 0 ? "chip1:\n" : "chip2:\n");
    if (fits != nullptr) {
      std::snprintf(buf, sizeof buf,
                    "# %zu samples; residual rms / max after the fit (SI); slow = rms of its "
                    "means over %zu blocks (white: noise alone):\n",
                    (*fits)[chip].sample_count, kThermalFitBlocks);
      out += i2 + buf;
      for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
        const auto& f = (*fits)[chip].channels[ch];
        std::snprintf(buf, sizeof buf,
                      "#   %-7s rms %.4g  max %.4g  (std before %.4g)  slow %.3g (white %.3g)\n",
                      kChannelNames[ch], f.rms_residual, f.max_abs_residual, f.raw_std,
                      f.slow_residual_rms, f.slow_residual_white);
        out += i2 + buf;
      }
    }
    std::snprintf(buf, sizeof buf, "temperature_min_c: %.17g\n", cc.temperature_min_c);
    out += i2 + buf;
    std::snprintf(buf, sizeof buf, "temperature_max_c: %.17g\n", cc.temperature_max_c);
    out += i2 + buf;
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      for (std::size_t k = 0; k < 4; ++k) {
        std::snprintf(buf, sizeof buf, "%s_c%zu: %.17g\n", kChannelNames[ch], k + 1,
                      cc.channels[ch].c[k]);
        out += i2 + buf;
      }
    }
  }
  return out;
}

}  // namespace hesa::estimation

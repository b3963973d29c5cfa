// Temperature compensation: a third-degree polynomial per chip and channel (thesis 2.1.2,
// eq. 2.4), evaluated from each chip's own temperature sensor, and its least-squares fit from a
// static thermal-ramp log.
//
//   offset(T) = C1·t³ + C2·t² + C3·t + C4,   t = T − reference_temperature_c   (°C)
//
// The polynomial is in the reference temperature's offset t (not in T itself as eq. 2.4 writes
// it) so that the normal equations stay well conditioned; the model is the same. Outside the
// fitted temperature range the polynomial is held at the range's edge (a cubic extrapolates
// badly). Accelerometer C4 is 0: in a static log the accelerometer offset cannot be told apart
// from gravity, so the thermal model carries only its temperature-dependent part and the standing
// calibration (StaticBiasCalibrator) measures the rest.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "common/schema.hpp"
#include "estimation/imu_types.hpp"

namespace hesa::estimation {

inline constexpr std::size_t kChipCount = 2;
inline constexpr std::size_t kChannelCount = 6;  ///< accel x,y,z (m/s²), gyro x,y,z (rad/s)
inline constexpr std::array<const char*, kChannelCount> kChannelNames = {
    "accel_x", "accel_y", "accel_z", "gyro_x", "gyro_y", "gyro_z"};

/// Coefficients of one channel: c[0] = C1 (per °C³) … c[3] = C4, SI units of the channel.
struct ThermalPolynomial {
  std::array<double, 4> c{};
  /// (C4 + C3·t) + t²·(C2 + C1·t): Estrin's form, the two halves in parallel (a shorter
  /// dependency chain than Horner's on the control path); ThermalModel::compensate() takes the
  /// same steps, so both give the same values.
  double evaluate(double t_c) const noexcept {
    return (c[3] + c[2] * t_c) + (t_c * t_c) * (c[1] + c[0] * t_c);
  }
};

struct ChipThermalCoefficients {
  std::array<ThermalPolynomial, kChannelCount> channels{};
  double temperature_min_c = -40.0;  ///< fitted range; outside it the edge value is held
  double temperature_max_c = 85.0;
};

struct ThermalModelConfig {
  bool enabled = false;  ///< off until a calibration file provides the coefficients
  double reference_temperature_c = 25.0;
  std::array<ChipThermalCoefficients, kChipCount> chips{};
};

/// The `thermal` keys: enabled, reference_temperature_c, and chip1/chip2 sub-sections with
/// temperature_min_c, temperature_max_c and <channel>_c1 … _c4 (SI per °C^k, see key text).
void describe(schema::Section& section, ThermalModelConfig& config);

class ThermalModel {
 public:
  explicit ThermalModel(const ThermalModelConfig& config);

  /// rt-safe. Subtracts the modelled offset of chip `chip` (0 or 1) at its temperature.
  void compensate(std::size_t chip, ImuSi& reading) const noexcept;
  /// rt-safe. The same on the six channels of chip `chip` at temperature_c; inline: it runs for
  /// both chips of every device sample on the control thread.
  void compensate(std::size_t chip, double temperature_c, ImuChannels& channels) const noexcept;
  /// rt-safe. The modelled offset of one channel.
  double offset(std::size_t chip, std::size_t channel, double temperature_c) const noexcept;
  const ThermalModelConfig& config() const noexcept { return config_; }

 private:
  /// Coefficient k (C1 … C4) of the six channels of one chip, so compensate() evaluates the six
  /// polynomials together (the same steps as ThermalPolynomial::evaluate).
  using Channels = ImuChannels;
  static_assert(Channels::RowsAtCompileTime == static_cast<int>(kChannelCount));
  ThermalModelConfig config_;
  std::array<std::array<Channels, 4>, kChipCount> coefficients_{};
};

// rt-safe
inline void ThermalModel::compensate(std::size_t chip, double temperature_c,
                                     ImuChannels& x) const noexcept {
  // offset() of every channel, with the temperature clamped once and the six polynomials
  // evaluated side by side (the same steps as ThermalPolynomial::evaluate, so the same values).
  if (!config_.enabled || chip >= kChipCount || !std::isfinite(temperature_c)) return;
  const auto& cc = config_.chips[chip];
  const double t = std::clamp(temperature_c, cc.temperature_min_c, cc.temperature_max_c) -
                   config_.reference_temperature_c;
  const auto& k = coefficients_[chip];
  x -= (k[3] + k[2] * t) + (t * t) * (k[1] + k[0] * t);
}

// rt-safe
inline void ThermalModel::compensate(std::size_t chip, ImuSi& r) const noexcept {
  ImuChannels x = to_channels(r);
  compensate(chip, r.temperature_c, x);
  r = to_imu_si(x, r.temperature_c);
}

/// One static sample of one chip, thermally ramping (SI, chip's own axes).
struct ThermalPoint {
  double temperature_c = 0.0;
  Vec3 accel_m_s2 = Vec3::Zero();
  Vec3 gyro_rad_s = Vec3::Zero();
};

struct ThermalChannelFit {
  double rms_residual = 0.0;  ///< SI unit of the channel, after subtracting the fitted poly
  double max_abs_residual = 0.0;
  double raw_std = 0.0;  ///< standard deviation before compensation (for comparison)
  /// rms of the residual's means over kThermalFitBlocks consecutive blocks of the points (time
  /// order), and what white noise of rms_residual alone would give (rms_residual / √block).
  /// Much above it: the residual is slow (bias drift, or a shape the cubic misses) and, on a
  /// single ramp where the temperature follows time, the fit has taken part of that slow error
  /// into the polynomial: its offsets are uncertain by about slow_residual_rms.
  double slow_residual_rms = 0.0;
  double slow_residual_white = 0.0;
};

inline constexpr std::size_t kThermalFitBlocks = 100;

struct ChipThermalFit {
  ChipThermalCoefficients coefficients;
  std::array<ThermalChannelFit, kChannelCount> channels{};
  std::size_t sample_count = 0;
};

/// Least squares of eq. 2.4 over `points` (in time order, for the slow residual). Throws
/// std::invalid_argument (saying what to do) with fewer than 100 points, a temperature span below
/// min_span_c, or non-finite values.
ChipThermalFit fit_chip_thermal(std::span<const ThermalPoint> points,
                                double reference_temperature_c, double min_span_c = 3.0);

/// The `thermal:` block of a calibration file (plain YAML emitter: only config/ may use the YAML
/// library; config/ loads it with describe() above). Every line starts with `indent`; fits,
/// when given, are written as comments (residuals per channel).
std::string emit_thermal_yaml(const ThermalModelConfig& config,
                              const std::array<ChipThermalFit, kChipCount>* fits,
                              std::size_t chip_count, const std::string& indent);

}  // namespace hesa::estimation

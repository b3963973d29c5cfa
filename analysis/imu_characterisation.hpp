// Static characterisation of one yIMU device (thesis 2.1.4–2.1.7, 2.5.2–2.5.5): the six
// channels of chip 1, chip 2 and the fused device (estimation::DualChipFusion) each through the
// Allan deviation, the Welch PSD, the noise distribution and the Markov drift analysis; with a
// thermal log, the temperature lines of Table 2.2; and the filter / rest-detection parameters
// the measurements imply (`hesa analyze --suggest-config`).
//
// Channel units follow the thesis's tables: accelerometer m/s², gyroscope °/s.
// Analysis tool, not rt code: allocates.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/allan_deviation.hpp"
#include "analysis/markov_drift.hpp"
#include "analysis/noise_distribution.hpp"
#include "analysis/noise_spectrum.hpp"
#include "analysis/temperature_fit.hpp"
#include "common/imu_sample.hpp"
#include "estimation/dual_chip_fusion.hpp"
#include "estimation/mpu6050_converter.hpp"

namespace hesa::analysis {

inline constexpr std::size_t kAnalysisChannelCount = 6;
/// accX accY accZ gyroX gyroY gyroZ, as the thesis's tables name them.
inline constexpr std::array<const char*, kAnalysisChannelCount> kAnalysisChannelNames = {
    "accX", "accY", "accZ", "gyroX", "gyroY", "gyroZ"};
inline constexpr bool is_gyro_channel(std::size_t c) noexcept { return c >= 3; }
/// The unit of channel c's values.
inline constexpr const char* channel_unit(std::size_t c) noexcept {
  return is_gyro_channel(c) ? "deg/s" : "m/s^2";
}

enum class Source : std::size_t { kChip1 = 0, kChip2 = 1, kFused = 2 };
inline constexpr std::array<const char*, 3> kSourceNames = {"chip 1", "chip 2", "fused"};

/// One source's six channels (accel m/s², gyro °/s) and its temperature, one value per sample.
struct ChannelSeries {
  std::array<std::vector<double>, kAnalysisChannelCount> values;
  std::vector<double> temperature_c;
};

/// A device's static log as series: chip 1 and chip 2 in their own axes, fused in chip 1's.
struct DeviceSeries {
  bool has_chip2 = false;
  std::array<ChannelSeries, 3> source;  ///< indexed by Source
  double rate_hz = 0.0;                 ///< from the median stamp interval
  std::size_t samples = 0;
  std::size_t sequence_gaps = 0;      ///< lost samples (seq jumps), not filled in
  std::size_t saturated_samples = 0;  ///< samples with a channel at full scale (kept)
  double duration_s = 0.0;
};

/// Converts (estimation::Mpu6050Converter) and fuses (estimation::DualChipFusion) one device's
/// samples, which must all be of one device and in time order, on `threads` threads (0: one per
/// hardware thread; the result does not depend on it). Throws std::invalid_argument on fewer than 2
/// samples, a non-finite value, or a chip that is missing in some samples only (the first such
/// sample).
DeviceSeries build_device_series(const std::vector<DeviceSample>& samples, SampleUnits units,
                                 const estimation::Mpu6050ConverterConfig& conversion,
                                 const estimation::DualChipFusionConfig& fusion,
                                 std::size_t threads = 0);

struct CharacterisationConfig {
  AllanConfig allan;
  WelchConfig welch;
  HistogramConfig histogram;
  MarkovConfig markov;
  /// Threads that characterise channels in parallel (0: one per hardware thread). The results
  /// do not depend on it.
  std::size_t threads = 0;
};

struct ChannelCharacterisation {
  double mean = 0.0;  ///< static bias (and gravity on the up axis)
  AllanCurve allan;
  AllanSummary allan_summary;
  PowerSpectrum psd;
  SpectrumSummary psd_summary;
  NoiseDistribution distribution;
  MarkovDrift drift;
};

/// Every analysis of one channel. Throws std::invalid_argument when the series is too short
/// (under one PSD segment or 20 Markov windows).
ChannelCharacterisation characterise_channel(const std::vector<double>& y, double rate_hz,
                                             const CharacterisationConfig& config);

struct DeviceCharacterisation {
  double rate_hz = 0.0;
  bool has_chip2 = false;
  std::array<std::optional<std::array<ChannelCharacterisation, kAnalysisChannelCount>>, 3> source;
};

/// Every channel of every source (chip 1, chip 2 and fused when the device has chip 2), on
/// config.threads threads. Throws what characterise_channel throws (the first channel's).
DeviceCharacterisation characterise_device(const DeviceSeries& series,
                                           const CharacterisationConfig& config);

/// Table 2.2: per source and channel, the line against that source's temperature (fused: the
/// mean of the two chips' temperatures). Throws std::invalid_argument when the temperature
/// spans less than min_span_c.
struct TemperatureCharacterisation {
  std::array<std::optional<std::array<TemperatureFit, kAnalysisChannelCount>>, 3> source;
};
TemperatureCharacterisation characterise_temperature(const DeviceSeries& thermal,
                                                     double min_span_c = 2.0);

/// What the measurements imply for the OrientationFilter and RestDetector (SI units, as in
/// their configs); each with the reasoning in `why`.
struct SuggestedParameter {
  std::string key;
  double value = 0.0;
  std::string why;
};
/// From the fused device when it exists, else chip 1. `standstill` gives the static bias.
std::vector<SuggestedParameter> suggest_parameters(const DeviceCharacterisation& result);

}  // namespace hesa::analysis

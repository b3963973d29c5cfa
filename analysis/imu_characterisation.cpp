#include "analysis/imu_characterisation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

namespace hesa::analysis {

using estimation::ConvertedChip;
using estimation::FusionOutput;
using estimation::ImuSi;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kGravityM_s2 = 9.80665;

void set(ChannelSeries& s, std::size_t i, const ImuSi& si) {
  for (std::size_t a = 0; a < 3; ++a) {
    s.values[a][i] = si.accel_m_s2[static_cast<Eigen::Index>(a)];
    s.values[3 + a][i] = si.gyro_rad_s[static_cast<Eigen::Index>(a)] * kDegPerRad;
  }
  s.temperature_c[i] = si.temperature_c;
}

std::size_t thread_count(std::size_t requested) {
  return requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

DeviceSeries build_device_series(const std::vector<DeviceSample>& samples, SampleUnits units,
                                 const estimation::Mpu6050ConverterConfig& conversion,
                                 const estimation::DualChipFusionConfig& fusion,
                                 std::size_t threads) {
  if (samples.size() < 2) {
    throw std::invalid_argument("build_device_series: " + std::to_string(samples.size()) +
                                " samples of the device (need a static log of minutes)");
  }
  const estimation::Mpu6050Converter converter(conversion);
  const estimation::DualChipFusion fuser(fusion);
  const std::size_t n = samples.size();
  DeviceSeries out;
  out.has_chip2 = samples.front().has_chip2;
  out.samples = n;
  for (std::size_t s = 0; s < (out.has_chip2 ? 3u : 1u); ++s) {
    for (auto& v : out.source[s].values) v.resize(n);
    out.source[s].temperature_c.resize(n);
  }
  std::vector<std::int64_t> intervals(n - 1);
  // Samples are independent: each thread converts and fuses one contiguous range.
  struct Range {
    std::size_t begin = 0, end = 0, gaps = 0, saturated = 0;
    std::string error;  ///< the range's first bad sample
  };
  const auto work = [&](Range& r) {
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const DeviceSample& d = samples[i];
      if (d.has_chip2 != out.has_chip2) {
        r.error = "build_device_series: sample " + std::to_string(i) +
                  (d.has_chip2 ? " has" : " lacks") + " chip 2 unlike the first sample";
        return;
      }
      if (i > 0) {
        intervals[i - 1] = d.stamp_ns - samples[i - 1].stamp_ns;
        const auto step = static_cast<std::uint16_t>(d.seq - samples[i - 1].seq);
        if (step > 1) r.gaps += static_cast<std::size_t>(step - 1);
      }
      const ConvertedChip c1 = converter.convert(d.chip1, units);
      if (!c1.finite) {
        r.error =
            "build_device_series: sample " + std::to_string(i) + ": chip 1 value is not finite";
        return;
      }
      bool saturated = c1.saturated != 0;
      set(out.source[0], i, c1.si);
      if (out.has_chip2) {
        const ConvertedChip c2 = converter.convert(d.chip2, units);
        if (!c2.finite) {
          r.error =
              "build_device_series: sample " + std::to_string(i) + ": chip 2 value is not finite";
          return;
        }
        saturated = saturated || c2.saturated != 0;
        set(out.source[1], i, c2.si);
        FusionOutput f = fuser.fuse(c1.si, true, &c2.si, true);
        f.fused.temperature_c = 0.5 * (c1.si.temperature_c + c2.si.temperature_c);
        set(out.source[2], i, f.fused);
      }
      if (saturated) ++r.saturated;
    }
  };
  const std::size_t workers = std::min(thread_count(threads), std::max<std::size_t>(1, n / 65536));
  std::vector<Range> ranges(workers);
  for (std::size_t t = 0; t < workers; ++t) {
    ranges[t].begin = n * t / workers;
    ranges[t].end = n * (t + 1) / workers;
  }
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back([&, t] { work(ranges[t]); });
    work(ranges[0]);
  }  // joined
  for (const Range& r : ranges) {
    if (!r.error.empty()) throw std::invalid_argument(r.error);  // the first bad sample
    out.sequence_gaps += r.gaps;
    out.saturated_samples += r.saturated;
  }
  std::nth_element(intervals.begin(),
                   intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2),
                   intervals.end());
  const std::int64_t median_ns = intervals[intervals.size() / 2];
  if (median_ns <= 0) {
    throw std::invalid_argument("build_device_series: the median stamp interval is not positive");
  }
  out.rate_hz = 1e9 / static_cast<double>(median_ns);
  out.duration_s = static_cast<double>(samples.back().stamp_ns - samples.front().stamp_ns) * 1e-9;
  return out;
}

ChannelCharacterisation characterise_channel(const std::vector<double>& y, double rate_hz,
                                             const CharacterisationConfig& config) {
  ChannelCharacterisation out;
  long double sum = 0.0L;
  for (double v : y) sum += v;
  out.mean =
      static_cast<double>(sum / static_cast<long double>(std::max<std::size_t>(1, y.size())));
  out.allan = allan_deviation(y, 1.0 / rate_hz, config.allan);
  out.allan_summary = summarise_allan(out.allan);
  out.psd = welch_psd(y, rate_hz, config.welch);
  out.psd_summary = summarise_spectrum(out.psd, rate_hz, config.welch);
  out.distribution = noise_distribution(y, config.histogram);
  out.drift = markov_drift(y, rate_hz, config.markov);
  return out;
}

DeviceCharacterisation characterise_device(const DeviceSeries& series,
                                           const CharacterisationConfig& config) {
  DeviceCharacterisation out;
  out.rate_hz = series.rate_hz;
  out.has_chip2 = series.has_chip2;
  const std::size_t sources = series.has_chip2 ? 3 : 1;
  std::array<std::array<ChannelCharacterisation, kAnalysisChannelCount>, 3> channels;
  const std::size_t jobs = sources * kAnalysisChannelCount;
  // Channels are independent: worker threads take the next channel in order. Each channel's
  // result is the same whichever thread computes it.
  std::vector<std::exception_ptr> errors(jobs);
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t j = next.fetch_add(1); j < jobs; j = next.fetch_add(1)) {
      const std::size_t s = j / kAnalysisChannelCount, c = j % kAnalysisChannelCount;
      try {
        channels[s][c] = characterise_channel(series.source[s].values[c], series.rate_hz, config);
      } catch (...) {
        errors[j] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min(thread_count(config.threads), jobs);
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }  // joined
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);  // the first channel's error, as a serial run gives
  }
  for (std::size_t s = 0; s < sources; ++s) out.source[s] = std::move(channels[s]);
  return out;
}

TemperatureCharacterisation characterise_temperature(const DeviceSeries& thermal,
                                                     double min_span_c) {
  TemperatureCharacterisation out;
  for (std::size_t s = 0; s < 3; ++s) {
    if (s > 0 && !thermal.has_chip2) continue;
    std::array<TemperatureFit, kAnalysisChannelCount> fits;
    for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
      fits[c] =
          fit_temperature(thermal.source[s].values[c], thermal.source[s].temperature_c, min_span_c);
    }
    out.source[s] = fits;
  }
  return out;
}

std::vector<SuggestedParameter> suggest_parameters(const DeviceCharacterisation& result) {
  const std::size_t s = result.source[2] ? 2 : 0;
  if (!result.source[s]) {
    throw std::invalid_argument("suggest_parameters: no characterised source");
  }
  const auto& ch = *result.source[s];
  const double dt = 1.0 / result.rate_hz;
  double gyro_var_rad2 = 0.0, accel_var = 0.0, gyro_bias_rad2 = 0.0;
  double gyro_n_rad = 0.0, accel_n = 0.0, gyro_b_rad = 0.0, gyro_tc = 0.0;
  for (std::size_t a = 0; a < 3; ++a) {
    accel_var += ch[a].distribution.variance;
    accel_n = std::max(accel_n, ch[a].allan_summary.random_walk);
    const auto& g = ch[3 + a];
    gyro_var_rad2 += g.distribution.variance / (kDegPerRad * kDegPerRad);
    gyro_bias_rad2 += g.mean * g.mean / (kDegPerRad * kDegPerRad);
    gyro_n_rad = std::max(gyro_n_rad, g.allan_summary.random_walk / kDegPerRad);
    gyro_b_rad = std::max(gyro_b_rad, g.allan_summary.point_b / kDegPerRad);
    if (g.drift.found) {
      gyro_tc = gyro_tc == 0.0 ? g.drift.correlation_time_s
                               : std::min(gyro_tc, g.drift.correlation_time_s);
    }
  }
  const double gyro_rms = std::sqrt(gyro_var_rad2);
  const double accel_rms = std::sqrt(accel_var);
  const double gyro_bias = std::sqrt(gyro_bias_rad2);
  std::vector<SuggestedParameter> out;
  const std::string from = std::string("from the ") + kSourceNames[s] + " measurements";
  // Tilt correction: gyro angle random walk over T equals the low-passed accel tilt noise,
  // N_g·√T = (N_a / g)/√(2T)  ⇒  T = N_a / (√2·g·N_g).
  const double t_accel = accel_n / (std::sqrt(2.0) * kGravityM_s2 * gyro_n_rad);
  out.push_back({"orientation_filter.accel_time_constant_s", t_accel,
                 "gyro angle random walk over T equals the accel tilt noise low-passed over T "
                 "(N_a / (sqrt2 g N_g)), " +
                     from});
  // Bias follower at rest: its white-noise error σ_g·√(dt/2T) equals the bias instability,
  // capped at half the drift correlation time so it still follows the drift.
  double t_bias = gyro_n_rad * gyro_n_rad / (2.0 * gyro_b_rad * gyro_b_rad);
  (void)dt;
  if (gyro_tc > 0.0) t_bias = std::min(t_bias, 0.5 * gyro_tc);
  out.push_back({"orientation_filter.bias_time_constant_s", t_bias,
                 "white-noise error of the bias follower equals the bias instability "
                 "(N_g^2 / (2 B^2)), at most half the Markov correlation time, " +
                     from});
  out.push_back({"orientation_filter.rest_gyro_threshold_rad_s", 3.0 * gyro_rms,
                 "3 x RMS gyro noise (sqrt of the summed axis variances), " + from});
  out.push_back({"orientation_filter.rest_accel_threshold_m_s2", 3.0 * accel_rms,
                 "3 x RMS accel noise (sqrt of the summed axis variances), " + from});
  out.push_back({"orientation_filter.rest_gyro_bias_max_rad_s", 2.0 * gyro_bias + 3.0 * gyro_b_rad,
                 "2 x the measured static gyro bias norm + 3 x the bias instability, " + from});
  out.push_back({"rest_detector.gyro_threshold_rad_s", gyro_bias + 4.0 * gyro_rms,
                 "static gyro bias norm + 4 x RMS gyro noise (|w| before bias removal), " + from});
  out.push_back({"rest_detector.accel_deviation_m_s2", 4.0 * accel_rms,
                 "4 x RMS accel noise (|a - running mean| per sample), " + from});
  return out;
}

}  // namespace hesa::analysis

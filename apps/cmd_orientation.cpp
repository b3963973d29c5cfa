// `hesa orientation --input IMU.csv --output OUT.csv [--config FILE]` (formats.md §2): runs the
// controller's orientation filter (estimation/orientation_filter.hpp, gyro + accelerometer only)
// over an imu-csv v1 file and writes one row per input row: t_s,q_w,q_x,q_y,q_z (sensor→world,
// world z up, heading arbitrary), then the extra columns bias_{x,y,z}_rad_s, at_rest, flags.
//
// --bias-from-rest S: the gyro bias is the mean gyro of the file's first S seconds (the device
// must rest then), given to the filter before the first sample (the file is read twice).
// --bias X,Y,Z: a known gyro bias in rad/s (e.g. a calibration file's), the same way.
//
// --config FILE: a YAML file with an optional `orientation:` section (the keys of
// OrientationFilterConfig, `hesa orientation --print-config` shows them with their defaults).
// Until the device file (apps/support/hesa_config) carries the `orientation` section, this is a
// file of its own, not the device file.
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "apps/support/output_files.hpp"
#include "common/schema.hpp"
#include "config/loader.hpp"
#include "drivers/log/imu_csv.hpp"
#include "estimation/orientation_filter.hpp"

namespace hesa::app {
namespace {

struct OrientationOptions {
  std::string input;
  std::string output;
  std::string config_file;
  double bias_from_rest_s = 0.0;
  std::vector<double> bias_rad_s;
  bool print_config = false;
  bool force = false;
};

/// The default `orientation:` block (what --print-config prints and the docs quote).
std::string default_yaml_block() {
  estimation::OrientationFilterConfig c;
  schema::Section s("orientation", "orientation filter");
  describe(s, c);
  std::string text = "orientation:\n";
  for (const auto& f : s.fields()) {
    char value[64];
    std::snprintf(value, sizeof value, "%.10g", *f.real);
    text += "  " + f.key + ": " + value + "  # " + f.description + "\n";
  }
  return text;
}

estimation::OrientationFilterConfig load_config(const std::string& path) {
  estimation::OrientationFilterConfig c;
  bool present = false;
  schema::Section root;
  describe(root.section("orientation", "orientation filter", &present), c);
  config::load_file(path, root);  // throws ConfigError naming file, line, key
  return c;
}

/// The mean gyro of a file's first `seconds`, and why it cannot be used if it cannot.
struct RestBias {
  Vec3 bias = Vec3::Zero();
  std::size_t samples = 0;
  std::string error;  ///< empty: the window is usable
};

// A device at rest shows only sensor noise: an MPU-6050's gyro noise (0.005 deg/s/sqrt(Hz), about
// 0.001 rad/s rms in its band) and accelerometer noise (400 ug/sqrt(Hz), about 0.04 m/s^2 rms) are
// far below these spreads, which a hand holding the device still already exceeds. A window that
// moves would put the motion into the bias, so it is refused.
constexpr double kRestGyroSpreadRadS = 0.02;
constexpr double kRestAccelSpreadMS2 = 0.2;
constexpr std::size_t kRestMinSamples = 10;

RestBias bias_from_rest(const std::string& path, double seconds) {
  log::ImuCsvReader reader;
  reader.open(path);  // a malformed file throws FormatError (file, line, column)
  log::ImuCsvSample sample;
  Vec3 gyro_sum = Vec3::Zero(), gyro_sq = Vec3::Zero();
  Vec3 acc_sum = Vec3::Zero(), acc_sq = Vec3::Zero();
  RestBias r;
  double t0 = 0.0;
  while (reader.next(sample)) {
    if (r.samples == 0) t0 = sample.t_s;
    if (sample.t_s - t0 > seconds) break;
    const Vec3 g(sample.gyr_rad_s[0], sample.gyr_rad_s[1], sample.gyr_rad_s[2]);
    const Vec3 a(sample.acc_m_s2[0], sample.acc_m_s2[1], sample.acc_m_s2[2]);
    gyro_sum += g;
    gyro_sq += g.cwiseAbs2();
    acc_sum += a;
    acc_sq += a.cwiseAbs2();
    ++r.samples;
  }
  if (r.samples < kRestMinSamples) {
    r.error = "only " + std::to_string(r.samples) + " samples in that window (at least " +
              std::to_string(kRestMinSamples) + " needed): give a longer rest";
    return r;
  }
  const double n = static_cast<double>(r.samples);
  r.bias = gyro_sum / n;
  const Vec3 gyro_spread = (gyro_sq / n - r.bias.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Vec3 acc_mean = acc_sum / n;
  const Vec3 acc_spread = (acc_sq / n - acc_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  if (!r.bias.allFinite() || gyro_spread.maxCoeff() > kRestGyroSpreadRadS ||
      acc_spread.maxCoeff() > kRestAccelSpreadMS2) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the device is not at rest in that window (gyro spread %.4f rad/s, limit %.2f; "
                  "accelerometer spread %.3f m/s^2, limit %.1f): give the length of a window in "
                  "which it rests, or --bias X,Y,Z",
                  gyro_spread.maxCoeff(), kRestGyroSpreadRadS, acc_spread.maxCoeff(),
                  kRestAccelSpreadMS2);
    r.error = text;
  }
  return r;
}

int run(const OrientationOptions& o) {
  if (o.print_config) {
    const std::string text = default_yaml_block();
    std::fwrite(text.data(), 1, text.size(), stdout);
    return kExitOk;
  }
  if (o.input.empty() || o.output.empty()) {
    std::fprintf(stderr, "hesa orientation: --input and --output are required\n");
    return kExitUsage;
  }
  if (o.bias_from_rest_s > 0.0 && !o.bias_rad_s.empty()) {
    std::fprintf(stderr, "hesa orientation: give either --bias-from-rest or --bias, not both\n");
    return kExitUsage;
  }
  estimation::OrientationFilterConfig config;
  if (!o.config_file.empty()) {
    try {
      config = load_config(o.config_file);
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "hesa orientation: %s\n", e.what());
      return kExitFailure;
    }
  }
  estimation::OrientationFilter filter(config);  // validates again (throws with the key)
  std::optional<Vec3> start_bias;
  if (o.bias_from_rest_s > 0.0) {
    const RestBias rest = bias_from_rest(o.input, o.bias_from_rest_s);
    if (!rest.error.empty()) {
      std::fprintf(stderr, "hesa orientation: --bias-from-rest %g: %s: %s\n", o.bias_from_rest_s,
                   o.input.c_str(), rest.error.c_str());
      return kExitFailure;
    }
    std::printf("gyro bias from the first %g s at rest (%zu samples): %.6f, %.6f, %.6f rad/s\n",
                o.bias_from_rest_s, rest.samples, rest.bias.x(), rest.bias.y(), rest.bias.z());
    start_bias = rest.bias;
  } else if (o.bias_rad_s.size() == 3) {
    start_bias = Vec3(o.bias_rad_s[0], o.bias_rad_s[1], o.bias_rad_s[2]);
  }
  if (start_bias) {
    const double limit = config.rest_gyro_bias_max_rad_s;
    if (!start_bias->allFinite() || start_bias->cwiseAbs().maxCoeff() > limit) {
      std::fprintf(stderr,
                   "hesa orientation: the starting gyro bias %g, %g, %g rad/s is outside the "
                   "filter's range (orientation.rest_gyro_bias_max_rad_s = %g per axis): check "
                   "the bias or its units (rad/s)\n",
                   start_bias->x(), start_bias->y(), start_bias->z(), limit);
      return kExitFailure;
    }
    filter.set_gyro_bias(*start_bias);
  }

  check_outputs({o.input, o.config_file}, {o.output}, o.force);
  log::ImuCsvReader reader;
  reader.open(o.input);  // a malformed file throws FormatError (file, line, column)
  std::ofstream out(o.output, std::ios::binary);
  if (!out) {
    std::fprintf(stderr, "hesa orientation: cannot write %s\n", o.output.c_str());
    return kExitFailure;
  }
  log::OrientationWriter writer(
      out, {"bias_x_rad_s", "bias_y_rad_s", "bias_z_rad_s", "at_rest", "flags"},
      {{"source", "hesa orientation"},
       {"input", o.input},
       {"config", o.config_file.empty() ? std::string("defaults") : o.config_file}});

  log::ImuCsvSample sample;
  double last_t_s = 0.0;
  bool first = true;
  std::size_t rows = 0;
  std::size_t flagged = 0;
  while (reader.next(sample)) {
    const double dt_s = first ? config.nominal_time_step_s : sample.t_s - last_t_s;
    first = false;
    last_t_s = sample.t_s;
    filter.update(Vec3(sample.gyr_rad_s[0], sample.gyr_rad_s[1], sample.gyr_rad_s[2]),
                  Vec3(sample.acc_m_s2[0], sample.acc_m_s2[1], sample.acc_m_s2[2]), dt_s);
    const auto& s = filter.state();
    const std::array<double, 4> q{s.sensor_to_world.w(), s.sensor_to_world.x(),
                                  s.sensor_to_world.y(), s.sensor_to_world.z()};
    const std::array<double, 5> extras{s.gyro_bias_rad_s.x(), s.gyro_bias_rad_s.y(),
                                       s.gyro_bias_rad_s.z(), s.at_rest ? 1.0 : 0.0,
                                       static_cast<double>(s.flags)};
    writer.write(sample.t_s, q, extras);
    ++rows;
    if ((s.flags & estimation::kOrientationInvalidFlags) != 0) ++flagged;
  }
  writer.flush();
  out.close();
  if (!out) {
    std::fprintf(stderr, "hesa orientation: writing %s failed\n", o.output.c_str());
    return kExitFailure;
  }
  std::printf("%s: %zu rows written to %s (%zu samples ignored, %zu rows flagged invalid)\n",
              o.input.c_str(), rows, o.output.c_str(),
              static_cast<std::size_t>(filter.state().ignored_samples), flagged);
  return kExitOk;
}

void register_orientation(CLI::App& root, Commands& commands) {
  auto options = std::make_shared<OrientationOptions>();
  CLI::App* sub =
      root.add_subcommand("orientation", "orientation filter over an imu-csv file (formats.md §2)");
  sub->add_option("--input", options->input, "imu-csv v1 file");
  sub->add_option("--output", options->output,
                  "output: t_s,q_w,q_x,q_y,q_z,bias_x_rad_s,bias_y_rad_s,bias_z_rad_s,at_rest,"
                  "flags");
  sub->add_option("--config", options->config_file,
                  "YAML file with an `orientation:` section (see --print-config)");
  sub->add_option("--bias-from-rest", options->bias_from_rest_s,
                  "start from the mean gyro of the first S seconds (the device rests then)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--bias", options->bias_rad_s, "start from this gyro bias, rad/s: X,Y,Z")
      ->delimiter(',')
      ->expected(3);
  sub->add_flag("--force", options->force,
                "replace an existing output file (an output that is an input is always refused)");
  sub->add_flag("--print-config", options->print_config,
                "print the default `orientation:` block and exit");
  commands.push_back({sub, [options] { return run(*options); }});
}

}  // namespace

HESA_REGISTER_COMMAND("orientation", register_orientation);

}  // namespace hesa::app

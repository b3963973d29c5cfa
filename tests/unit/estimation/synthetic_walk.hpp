// A small closed-form walking motion for the estimation tests: torso and thigh segment
// orientations (ISB frames), their world angular velocities and specific forces, sampled into
// SI DeviceSamples with mounting errors, noise and gyro bias. Independent of the estimator code
// except for the Z-X-Y composition, which test_hip_kinematics checks against AngleAxis products.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "common/body.hpp"
#include "common/imu_sample.hpp"
#include "common/math_types.hpp"
#include "common/units.hpp"

namespace hesa::estimation::testing {

inline Mat3 rot(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// Segment → world at the standing pose: seg x → world x, seg y (superior) → world z.
inline Mat3 standing_segment_to_world() {
  Mat3 c;
  c << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return c;
}

inline Mat3 random_rotation(std::mt19937& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec3 axis(n(rng), n(rng), n(rng));
  return rot(axis, max_angle_rad * u(rng));
}

struct Truth {
  double t_s = 0.0;
  std::array<double, 2> flexion_rad{}, adduction_rad{}, rotation_rad{}, flexion_velocity_rad_s{};
};

struct WalkScenario {
  double standing_s = 6.0;
  double walking_s = 60.0;
  double stop_at_s = -1.0;     ///< a stop of stop_length_s inside the walk (< 0: none)
  double stop_length_s = 5.0;
  double turn_rate_rad_s = 0.4;  ///< during turns (every 15 s, 4 s long)
  double rate_hz = 200.0;
  double mounting_error_rad = 15.0 * kRadPerDeg;
  double gyro_noise_rad_s = 0.004;
  double accel_noise_m_s2 = 0.04;
  double gyro_bias_rad_s = 0.02;  ///< per-axis constant bias magnitude (random sign)
  unsigned seed = 1;
};

/// Generated run: samples of all three devices interleaved by time, and the truth per tick.
struct WalkRun {
  std::vector<DeviceSample> samples;
  std::vector<Truth> truth;  ///< one per sample period
  std::array<Mat3, kDeviceCount> mounting{};  ///< segment → sensor
};

class SyntheticWalk {
 public:
  explicit SyntheticWalk(const WalkScenario& s) : s_(s) {}

  /// Walking envelope 0..1 and phase at time t (phase integrates a cadence that varies).
  void gait(double t, double& envelope, double& phase) const {
    const double walk_t = t - s_.standing_s;
    if (walk_t <= 0.0) { envelope = 0.0; phase = 0.0; return; }
    auto ramp = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : 0.5 - 0.5 * std::cos(kPi * x); };
    envelope = ramp(walk_t / 1.5);
    if (s_.stop_at_s > 0.0) {
      const double a = walk_t - s_.stop_at_s;
      if (a > 0.0) envelope *= (1.0 - ramp(a / 1.0)) + ramp((a - s_.stop_length_s) / 1.5);
    }
    if (walk_t > s_.walking_s) envelope *= 1.0 - ramp((walk_t - s_.walking_s) / 1.5);
    // cadence 0.9 Hz ± 0.15 Hz, slowly varying: phase = 2π ∫ f
    phase = 2.0 * kPi * (0.9 * walk_t - 0.15 * 20.0 / (2.0 * kPi) * std::cos(2.0 * kPi * walk_t / 20.0));
  }

  double heading(double t) const {
    // Turns of 4 s every 15 s of walking, alternating direction.
    const double walk_t = t - s_.standing_s;
    if (walk_t <= 0.0) return 0.3;
    double h = 0.3;
    for (int k = 0; k < 40; ++k) {
      const double start = 10.0 + 15.0 * k;
      const double dir = (k % 2 == 0) ? 1.0 : -1.0;
      const double in = std::clamp(walk_t - start, 0.0, 4.0);
      h += dir * s_.turn_rate_rad_s * in;
    }
    return h;
  }

  /// Clinical hip angles of a side at t.
  void hip(double t, Side side, double& flex, double& add, double& rot_rad) const {
    double e, p;
    gait(t, e, p);
    const double ph = side == Side::kLeft ? p + kPi : p;
    flex = e * kRadPerDeg * (10.0 + 20.0 * std::sin(ph) + 5.0 * std::sin(2.0 * ph));
    // Adduction and rotation lag flexion by about a quarter cycle or more, as in gait (adduction
    // peaks in early stance, flexion late in swing).
    add = e * kRadPerDeg * (4.0 * std::sin(ph - 1.8) + 1.0);
    rot_rad = e * kRadPerDeg * (4.0 * std::sin(ph + 2.0));
  }

  Mat3 torso_to_world(double t) const {
    double e, p;
    gait(t, e, p);
    const Mat3 sway = rot(Vec3::UnitZ(), kRadPerDeg * (4.0 * e + 2.0 * e * std::sin(2.0 * p))) *
                      rot(Vec3::UnitX(), kRadPerDeg * 3.0 * e * std::sin(p));
    return rot(Vec3::UnitZ(), heading(t)) * standing_segment_to_world() * sway;
  }

  Mat3 segment_to_world(DeviceId d, double t) const {
    const Mat3 torso = torso_to_world(t);
    if (d == DeviceId::kTorso) return torso;
    const Side side = d == DeviceId::kThighLeft ? Side::kLeft : Side::kRight;
    double f, a, r;
    hip(t, side, f, a, r);
    const double sign = side == Side::kRight ? 1.0 : -1.0;
    const Mat3 rel = rot(Vec3::UnitZ(), f) * rot(Vec3::UnitX(), sign * a) * rot(Vec3::UnitY(), sign * r);
    return torso * rel;
  }

  static Vec3 vee_rate(const Mat3& before, const Mat3& after, const Mat3& now, double two_h) {
    const Mat3 w = (after - before) / two_h * now.transpose();
    return Vec3(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
  }

  Vec3 world_rate(DeviceId d, double t) const {
    const double h = 1e-5;
    return vee_rate(segment_to_world(d, t - h), segment_to_world(d, t + h), segment_to_world(d, t),
                    2.0 * h);
  }

  WalkRun run() const {
    WalkRun out;
    std::mt19937 rng(s_.seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::array<Vec3, kDeviceCount> bias;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      out.mounting[d] = random_rotation(rng, s_.mounting_error_rad);
      for (int i = 0; i < 3; ++i) bias[d][i] = (n(rng) > 0 ? 1.0 : -1.0) * s_.gyro_bias_rad_s;
    }
    const double total = s_.standing_s + s_.walking_s + 2.0;
    const auto count = static_cast<std::size_t>(total * s_.rate_hz);
    const double dt = 1.0 / s_.rate_hz;
    for (std::size_t k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) * dt;
      double e, p;
      gait(t, e, p);
      for (std::size_t d = 0; d < kDeviceCount; ++d) {
        const auto id = static_cast<DeviceId>(d);
        const Mat3 seg = segment_to_world(id, t);
        const Mat3 sensor = seg * out.mounting[d].transpose();
        const Vec3 w_sensor = sensor.transpose() * world_rate(id, t) + bias[d];
        const Vec3 lin(0.8 * e * std::cos(2.0 * p), 0.0, 1.5 * e * std::sin(2.0 * p) + (d == 0 ? 0.0 : 0.5 * e * std::sin(p)));
        const Vec3 f_sensor = sensor.transpose() * (lin + Vec3(0, 0, kStandardGravity_m_s2));
        DeviceSample s;
        s.stamp_ns = static_cast<std::int64_t>(k) * static_cast<std::int64_t>(1e9 / s_.rate_hz);
        s.seq = static_cast<std::uint16_t>(k & 0xFFFF);
        s.device = id;
        s.has_chip2 = false;
        for (int i = 0; i < 3; ++i) {
          s.chip1.gyro[static_cast<std::size_t>(i)] = w_sensor[i] + s_.gyro_noise_rad_s * n(rng);
          s.chip1.accel[static_cast<std::size_t>(i)] = f_sensor[i] + s_.accel_noise_m_s2 * n(rng);
        }
        s.chip1.temperature = 30.0;
        out.samples.push_back(s);
      }
      Truth tr;
      tr.t_s = t;
      for (std::size_t sd = 0; sd < 2; ++sd) {
        const Side side = static_cast<Side>(sd);
        hip(t, side, tr.flexion_rad[sd], tr.adduction_rad[sd], tr.rotation_rad[sd]);
        double f1, f2, a, r;
        hip(t + 1e-5, side, f2, a, r);
        hip(t - 1e-5, side, f1, a, r);
        tr.flexion_velocity_rad_s[sd] = (f2 - f1) / 2e-5;
      }
      out.truth.push_back(tr);
    }
    return out;
  }

 private:
  WalkScenario s_;
};

}  // namespace hesa::estimation::testing

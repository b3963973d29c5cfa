// Property test over randomized ticks: random configs within the
// schema's ranges, random sample streams and operator inputs, random faults. Every tick, per
// side:
//   P1 the command is finite;
//   P2 abs(τ) ≤ torque_max_nm (S1), and abs(τ) ≤ sign_check_torque_nm in standby;
//   P3 τ is never larger than, nor opposite to, the torque asked for (assist: the strategy's,
//      standby: the sign check's), and is exactly zero in boot, calibrating and fault;
//   P4 abs(Δτ) ≤ torque_rate_max_nm_s · T (S4), except a step toward zero (never across it) for
//      a named reason: drives disabled (fault reaction S13, e-stop S16), S6/S8 removal, or the
//      asked-for torque itself dropping faster or reversing;
//   P5 never assist while standing (S26): with the gait gate closed abs(τ) never grows, and
//      after torque_max / rate + 1 tick of it τ is exactly zero;
//   P6 a latched fault means zero on both hips and drives disabled (S13);
//   P7 every mode change is legal and logged.
// Seeded and deterministic. Tick count: HESA_PROPERTY_TICKS in the environment, else
// kDefaultTicks (10^6; 10^5 under AddressSanitizer, whose build is ~10× slower).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "common/schema.hpp"
#include "common/units.hpp"
#include "safety/safety_config.hpp"
#include "safety/supervisor.hpp"

namespace hesa::safety {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr std::int64_t kDefaultTicks = 100'000;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::int64_t kDefaultTicks = 100'000;
#else
constexpr std::int64_t kDefaultTicks = 1'000'000;
#endif
#else
constexpr std::int64_t kDefaultTicks = 1'000'000;
#endif
constexpr std::int64_t kTicksPerEpisode = 20'000;

std::int64_t property_ticks() {
  if (const char* env = std::getenv("HESA_PROPERTY_TICKS")) {
    const long long n = std::atoll(env);
    if (n > 0) return n;
  }
  return kDefaultTicks;
}

/// splitmix64: tiny, fast, and the same sequence on every platform.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
};

SafetyConfig random_config(Rng& rng, double period_s) {
  for (;;) {
    SafetyConfig c;
    schema::Section section("safety", "");
    describe(section, c);
    for (auto& f : section.fields()) {
      if (f.real != nullptr) *f.real = rng.uniform(f.min, f.max);
      if (f.integer != nullptr) {
        *f.integer = static_cast<std::int64_t>(std::floor(rng.uniform(f.min, f.max + 1.0)));
        if (*f.integer > static_cast<std::int64_t>(f.max))
          *f.integer = static_cast<std::int64_t>(f.max);
      }
    }
    // Keep the stream timeout reachable at this T (else every episode is a config fault).
    if (c.stream_timeout_s <= 2.0 * period_s) c.stream_timeout_s = 2.0 * period_s + 0.001;
    if (c.stream_timeout_s > 0.5) c.stream_timeout_s = 0.5;
    if (validate(c).empty()) return c;
  }
}

struct Stats {
  std::int64_t ticks = 0;
  std::int64_t assist_ticks = 0;
  std::int64_t torque_ticks = 0;
  std::int64_t rate_limited_ticks = 0;
  std::int64_t exempt_steps = 0;
  std::int64_t fault_latches = 0;
  std::int64_t mode_changes = 0;
};

class Episode {
 public:
  Episode(std::uint64_t seed, Stats& stats) : rng_{seed}, stats_(stats) {
    const double periods[] = {0.0005, 0.001, 0.002};
    T_ = periods[rng_.next() % 3];
    cfg_ = random_config(rng_, T_);
    fault_rate_ = rng_.uniform(0.0, 0.002);  // per tick: from calm to a storm
  }

  void run(std::int64_t ticks) {
    Supervisor sup(cfg_, T_);
    ASSERT_TRUE(sup.config_valid()) << sup.config_problem();
    init();
    for (std::int64_t k = 0; k < ticks; ++k) {
      drive_inputs(k);
      sup.step(raw_, in_, legs_, out_);
      check(k);
      if (::testing::Test::HasFatalFailure()) return;
      stats_.ticks++;
    }
  }

 private:
  void init() {
    for (std::size_t d = 0; d < kDeviceCount; ++d) in_.devices[d].present = true;
    for (std::size_t s = 0; s < kSideCount; ++s) raw_.actuators[s].present = true;
    raw_.actuators[1].present = rng_.chance(0.9);
    temperature_c_ = {rng_.uniform(20.0, cfg_.drive_temperature_derate_start_c),
                      rng_.uniform(20.0, cfg_.drive_temperature_derate_start_c)};
  }

  void drive_inputs(std::int64_t k) {
    const double p = fault_rate_;
    now_ns_ += s_to_ns(T_);
    raw_.stamp_ns = now_ns_;
    // Operator: assist mostly wanted, occasional releases, resets, calibrations, e-stops.
    if (rng_.chance(0.001)) raw_.op.assist = !raw_.op.assist;
    if (!raw_.op.assist && rng_.chance(0.01)) raw_.op.assist = true;
    raw_.op.reset = rng_.chance(0.002);
    raw_.op.calibrate = rng_.chance(0.0002);
    if (rng_.chance(p * 0.1)) estop_ticks_ = static_cast<int>(rng_.uniform(1, 50));
    raw_.op.emergency_stop = estop_ticks_ > 0;
    if (estop_ticks_ > 0) --estop_ticks_;
    if (rng_.chance(p * 0.1)) link_down_ticks_ = static_cast<int>(rng_.uniform(1, 4000));
    raw_.op.link_alive = link_down_ticks_ <= 0;
    if (link_down_ticks_ > 0) --link_down_ticks_;
    raw_.previous_tick_overran = rng_.chance(p);
    raw_.bus = rng_.chance(p * 0.2) ? static_cast<BusState>(rng_.next() % 5) : BusState::kActive;

    // IMU streams: one sample per tick, dropouts, stamp faults, gaps, frozen values, NaN.
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      DeviceBatch& b = raw_.devices[d];
      if (rng_.chance(p * 0.1)) dropout_ticks_[d] = static_cast<int>(rng_.uniform(1, 60));
      if (dropout_ticks_[d] > 0 || rng_.chance(0.002)) {
        if (dropout_ticks_[d] > 0) --dropout_ticks_[d];
        b.count = 0;
      } else {
        // Usually one sample; sometimes a catch-up burst of several (within the tick).
        const std::size_t n = rng_.chance(0.01) ? 2 + rng_.next() % 3 : 1;
        b.count = static_cast<std::uint8_t>(n);
        for (std::size_t j = 0; j < n; ++j) {
          DeviceSample& s = b.samples[j];
          s.stamp_ns =
              now_ns_ -
              static_cast<std::int64_t>(n - 1 - j) * s_to_ns(T_) / static_cast<std::int64_t>(n) -
              static_cast<std::int64_t>(rng_.uniform(0.0, 1e5));
          if (rng_.chance(p * 0.05)) {
            s.stamp_ns += rng_.chance(0.5) ? -50'000'000 : 20'000'000'000;
          }
          seq_[d] =
              static_cast<std::uint16_t>(seq_[d] + 1u + (rng_.chance(p) ? rng_.next() % 8 : 0u));
          s.seq = seq_[d];
          s.has_chip2 = true;
          if (!rng_.chance(p * 0.5)) {  // else: the same values again (stuck-ish)
            for (std::size_t i = 0; i < 3; ++i) {
              last_[d].chip1.accel[i] = rng_.uniform(-20.0, 20.0);
              last_[d].chip1.gyro[i] = rng_.uniform(-5.0, 5.0);
            }
            last_[d].chip2 = last_[d].chip1;
          }
          s.chip1 = last_[d].chip1;
          s.chip2 = last_[d].chip2;
          if (rng_.chance(p * 0.02)) s.chip1.gyro[1] = std::numeric_limits<double>::quiet_NaN();
        }
      }
      DeviceHealth& h = in_.devices[d];
      h.saturated_samples = (b.count > 0 && rng_.chance(p * 50)) ? 1 : 0;
      h.chip_disagreement_accel_m_s2 =
          rng_.chance(p * 5) ? rng_.uniform(0.0, 10.0) : rng_.uniform(0.0, 0.5);
      h.chip_disagreement_gyro_rad_s = rng_.uniform(0.0, 0.05);
      h.orientation_initialised = k > 50;
      const double norm = rng_.chance(p * 0.05) ? 1.2 : 1.0 + rng_.uniform(-1e-7, 1e-7);
      h.orientation_wxyz = {norm, 0.0, 0.0, 0.0};
      h.orientation_plausible = !rng_.chance(p * 0.02);
    }

    // Drives: follow the enable, measure roughly what was commanded, heat up and cool down.
    for (std::size_t s = 0; s < kSideCount; ++s) {
      ActuatorFeedback& fb = raw_.actuators[s];
      if (!fb.present) continue;
      if (rng_.chance(p * 0.1)) silent_ticks_[s] = static_cast<int>(rng_.uniform(1, 80));
      fb.fresh = silent_ticks_[s] <= 0 && !rng_.chance(0.002);
      if (silent_ticks_[s] > 0) --silent_ticks_[s];
      if (fb.fresh) fb.stamp_ns = now_ns_;
      fb.enabled = out_.drives_enabled && !rng_.chance(p * 0.05);
      fb.torque_nm = out_.torque_command_nm[s] * rng_.uniform(0.9, 1.1) +
                     (rng_.chance(p * 0.3) ? rng_.uniform(-100.0, 100.0) : 0.0);
      temperature_c_[s] += rng_.uniform(-0.05, 0.05) + 2e-4 * std::fabs(out_.torque_command_nm[s]);
      temperature_c_[s] = std::fmax(15.0, temperature_c_[s]);
      if (temperature_c_[s] > cfg_.drive_temperature_limit_c + 5.0) temperature_c_[s] = 25.0;
      fb.temperature_c = temperature_c_[s];
      fb.drive_fault = rng_.chance(p * 0.05);
      fb.error_code = fb.drive_fault ? 0x2310u : 0u;
      fb.rejected_frames = rng_.chance(p) ? static_cast<std::uint32_t>(rng_.next() % 20) : 0u;
    }

    // Estimation, phase and control.
    if (out_.mode == Mode::kCalibrating) {
      in_.calibration_done = calibrating_ticks_++ > 200;
    } else {
      calibrating_ticks_ = 0;
    }
    in_.tick = static_cast<std::uint64_t>(k);
    in_.trunk_valid = !rng_.chance(0.001);
    in_.trunk_rate_rad_s = rng_.chance(p * 0.2) ? rng_.uniform(0.0, 10.0) : rng_.uniform(0.0, 0.3);
    in_.trunk_tilt_rad = rng_.uniform(-0.2, 0.2);
    phase_ += 2.0 * kPi * T_;
    for (std::size_t s = 0; s < kSideCount; ++s) {
      LegState& si = legs_[s];
      if (rng_.chance(0.0005)) walking_[s] = !walking_[s];
      si.walking = walking_[s];
      si.phase_confidence = rng_.chance(0.002) ? rng_.uniform() : rng_.uniform(0.6, 1.0);
      si.stride_period_estimate_s = rng_.chance(0.001) ? 0.0 : 1.0;
      si.stride_period_s = rng_.chance(0.002) ? rng_.uniform(0.2, 3.0) : rng_.uniform(0.9, 1.1);
      si.angles_valid = !rng_.chance(p * 0.05);
      const double excursion = rng_.chance(p * 0.5) ? rng_.uniform(-2.5, 2.5) : 0.0;
      si.hip_flexion_rad = 0.4 * std::sin(phase_ + static_cast<double>(s) * kPi) + excursion;
      si.hip_flexion_velocity_rad_s =
          2.5 * std::cos(phase_) + (rng_.chance(0.01) ? rng_.uniform(-20.0, 20.0) : 0.0);
      // Desired torque: smooth profile, random jumps and reversals, huge values, non-finite.
      double tau = amplitude_[s] * std::sin(phase_ * (1.0 + 0.1 * static_cast<double>(s)));
      if (rng_.chance(0.0005)) amplitude_[s] = rng_.uniform(-80.0, 80.0);
      if (rng_.chance(0.002)) tau = rng_.uniform(-100.0, 100.0);
      if (rng_.chance(p * 0.02)) tau = std::numeric_limits<double>::quiet_NaN();
      si.torque_desired_nm = tau;
      si.sign_check_torque_nm = rng_.chance(0.3) ? rng_.uniform(-6.0, 6.0) : 0.0;
      si.sign_check_passed = !rng_.chance(0.001);
    }
  }

  bool gait_ok(std::size_t s) const {
    const LegState& si = legs_[s];
    const double ratio = si.stride_period_estimate_s > 0.0
                             ? si.stride_period_s / si.stride_period_estimate_s
                             : std::numeric_limits<double>::quiet_NaN();
    return si.walking && si.phase_confidence >= cfg_.phase_confidence_min &&
           ratio >= cfg_.stride_period_ratio_min && ratio <= cfg_.stride_period_ratio_max;
  }

  void check(std::int64_t k) {
    const double step_nm = cfg_.torque_rate_max_nm_s * T_;
    const double tol = 1e-9 * (1.0 + cfg_.torque_max_nm);
    const auto closed_limit_ticks =
        static_cast<std::int64_t>(std::ceil(cfg_.torque_max_nm / step_nm)) + 1;
    if (out_.mode == Mode::kAssist) stats_.assist_ticks++;
    for (std::size_t i = 0; i < out_.event_count; ++i) {
      const Event& e = out_.events[i];
      if (e.kind == EventKind::kFault) stats_.fault_latches++;
      if (e.kind == EventKind::kModeChange) {
        stats_.mode_changes++;
        ASSERT_TRUE(is_legal_transition(static_cast<Mode>(e.code >> 8),
                                        static_cast<Mode>(e.code & 0xff)))
            << "tick " << k;  // P7
      }
    }
    if (out_.mode != previous_mode_) {
      bool logged = false;
      for (std::size_t i = 0; i < out_.event_count; ++i) {
        logged = logged || out_.events[i].kind == EventKind::kModeChange;
      }
      ASSERT_TRUE(logged) << "tick " << k;  // P7
    }
    if (out_.faults.any()) {  // P6
      ASSERT_FALSE(out_.drives_enabled) << "tick " << k;
      ASSERT_EQ(out_.mode, Mode::kFault) << "tick " << k;
    }
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const double tau = out_.torque_command_nm[s];
      const double prev = previous_[s];
      ASSERT_TRUE(std::isfinite(tau)) << "tick " << k;                      // P1
      ASSERT_LE(std::fabs(tau), cfg_.torque_max_nm + tol) << "tick " << k;  // P2
      if (out_.faults.any() || raw_.op.emergency_stop) {
        ASSERT_EQ(tau, 0.0) << "tick " << k;  // P6
      }
      // P3: the envelope of the asked-for torque in the mode that shaped it.
      double asked = 0.0;
      double bound = 0.0;
      if (out_.mode == Mode::kAssist) {
        asked = legs_[s].torque_desired_nm;
        bound = cfg_.torque_max_nm;
      } else if (out_.mode == Mode::kStandby) {
        asked = legs_[s].sign_check_torque_nm;
        bound = std::fmin(cfg_.sign_check_torque_nm, cfg_.torque_max_nm);
        if (previous_mode_ == Mode::kAssist)
          asked = legs_[s].torque_desired_nm;  // wind-down tick ends at 0
      }
      const double dc = std::isfinite(asked) ? std::fmax(-bound, std::fmin(bound, asked)) : 0.0;
      if (out_.mode == Mode::kAssist || out_.mode == Mode::kStandby) {
        ASSERT_GE(tau, std::fmin(0.0, dc) - tol) << "tick " << k << " side " << s;
        ASSERT_LE(tau, std::fmax(0.0, dc) + tol) << "tick " << k << " side " << s;
      } else {
        ASSERT_EQ(tau, 0.0) << "tick " << k << " mode " << mode_name(out_.mode);
      }
      if (tau != 0.0) stats_.torque_ticks++;
      // P4.
      const double delta = std::fabs(tau - prev);
      if (delta > step_nm + tol) {
        const bool toward_zero = tau * prev >= 0.0 && std::fabs(tau) < std::fabs(prev);
        const bool removal = out_.side_limits[s].test(Limit::kRangeOfMotion) ||
                             out_.side_limits[s].test(Limit::kSpeed);
        const bool asked_dropped = std::fabs(tau - dc) <= tol;
        const bool asked_reversed = tau == 0.0 && dc * prev <= 0.0;
        const bool no_drives = !out_.drives_enabled;
        ASSERT_TRUE(toward_zero && (no_drives || removal || asked_dropped || asked_reversed))
            << "tick " << k << " side " << s << ": " << prev << " -> " << tau << " (asked " << dc
            << ", step " << step_nm << ", mode " << mode_name(out_.mode) << ")";
        stats_.exempt_steps++;
      }
      if (out_.side_limits[s].test(Limit::kTorqueRate)) stats_.rate_limited_ticks++;
      // P5: with the gait gate closed in assist, torque never grows and reaches zero.
      if (out_.mode == Mode::kAssist && !gait_ok(s)) {
        ASSERT_LE(std::fabs(tau), std::fabs(prev) + tol) << "tick " << k << " side " << s;
        if (++gate_closed_ticks_[s] >= closed_limit_ticks) {
          ASSERT_EQ(tau, 0.0) << "tick " << k << " side " << s;
        }
      } else {
        gate_closed_ticks_[s] = 0;
      }
      previous_[s] = tau;
    }
    previous_mode_ = out_.mode;
  }

  Rng rng_;
  Stats& stats_;
  double T_ = 0.001;
  SafetyConfig cfg_;
  double fault_rate_ = 0.0;
  TickInput raw_;
  SupervisorInput in_;
  std::array<LegState, kSideCount> legs_{};
  SupervisorOutput out_;
  std::int64_t now_ns_ = 5'000'000'000;
  std::array<std::uint16_t, kDeviceCount> seq_{};
  std::array<DeviceSample, kDeviceCount> last_{};
  std::array<int, kDeviceCount> dropout_ticks_{};
  std::array<int, kSideCount> silent_ticks_{};
  std::array<double, kSideCount> temperature_c_{};
  std::array<double, kSideCount> amplitude_{8.0, -6.0};
  std::array<bool, kSideCount> walking_{true, true};
  std::array<double, kSideCount> previous_{};
  std::array<std::int64_t, kSideCount> gate_closed_ticks_{};
  Mode previous_mode_ = Mode::kBoot;
  int estop_ticks_ = 0;
  int link_down_ticks_ = 0;
  int calibrating_ticks_ = 0;
  double phase_ = 0.0;
};

TEST(SafetyProperty, S1_S4_S26_randomized_ticks_hold_every_invariant) {
  const std::int64_t total = property_ticks();
  Stats stats;
  std::uint64_t seed = 0x5afe700;
  for (std::int64_t done = 0; done < total; done += kTicksPerEpisode) {
    Episode episode(seed++, stats);
    episode.run(std::min(kTicksPerEpisode, total - done));
    if (HasFatalFailure()) return;
  }
  EXPECT_EQ(stats.ticks, total);
  // The test is only as good as what it reached: assistance, limits, faults, transitions.
  EXPECT_GT(stats.assist_ticks, total / 10);
  EXPECT_GT(stats.torque_ticks, total / 10);
  EXPECT_GT(stats.rate_limited_ticks, total / 1000);
  EXPECT_GT(stats.exempt_steps, 0);
  EXPECT_GT(stats.fault_latches, total / 20000);
  EXPECT_GT(stats.mode_changes, total / 20000);
  std::printf(
      "property: %lld ticks, %lld assist, %lld with torque, %lld rate-limited, "
      "%lld exempt steps toward zero, %lld fault latches, %lld mode changes\n",
      static_cast<long long>(stats.ticks), static_cast<long long>(stats.assist_ticks),
      static_cast<long long>(stats.torque_ticks), static_cast<long long>(stats.rate_limited_ticks),
      static_cast<long long>(stats.exempt_steps), static_cast<long long>(stats.fault_latches),
      static_cast<long long>(stats.mode_changes));
}

}  // namespace
}  // namespace hesa::safety

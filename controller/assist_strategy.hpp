// The hip-assist strategies and the per-leg logic around them: ramps in and out (S5),
// parameter changes at a stride boundary (S5), zero torque whenever the phase is unknown.
//
//   zero               transparent: 0 Nm
//   hesa_phase         τ = A·f(gait phase)   (ASU HeSA phase-oscillator controller)
//   spline_profile     an extension burst and a flexion burst, each onset/peak/offset in % of
//                      the gait cycle and a peak torque (Harvard / Stanford hip studies)
//   delayed_feedback   τ_R = κ·y(t − Δt), τ_L = −κ·y(t − Δt), y = sin q_R − sin q_L
//                      (Samsung GEMS, Lim et al. 2019): needs no phase estimator
//   bench              constant, sine or chirp, only with bench_mode and its own lower limit
//
// The strategy never limits for safety: the supervisor does that after it (S1–S9).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/body.hpp"
#include "common/schema.hpp"
#include "common/tick.hpp"

namespace hesa::controller {

enum class StrategyKind : std::size_t {
  kZero = 0,
  kHesaPhase = 1,
  kSplineProfile = 2,
  kDelayedFeedback = 3,
  kBench = 4
};
enum class TorqueUnit : std::size_t { kNm = 0, kNmPerKg = 1 };
enum class BenchProfile : std::size_t { kConstant = 0, kSine = 1, kChirp = 2 };

/// A strategy torque magnitude as the device file states it, in the unit `assist.torque_unit`
/// names (Nm, or Nm per kg of wearer mass). It is not a torque: only TorqueScale::nm() turns it
/// into one, so a number in Nm/kg can never reach the drives as Nm.
struct TorqueMagnitude {
  double in_unit = 0.0;
};

/// The conversion of TorqueMagnitude to Nm for one `assist.torque_unit` and wearer mass.
class TorqueScale {
 public:
  TorqueScale() = default;
  TorqueScale(TorqueUnit unit, double mass_kg) noexcept
      : nm_per_unit_(unit == TorqueUnit::kNmPerKg ? mass_kg : 1.0) {}
  [[nodiscard]] double nm(TorqueMagnitude m) const noexcept { return nm_per_unit_ * m.in_unit; }
  /// Nm per unit: the wearer's mass for Nm/kg, else 1.
  [[nodiscard]] double nm_per_unit() const noexcept { return nm_per_unit_; }

 private:
  double nm_per_unit_ = 1.0;
};

struct HesaPhaseConfig {
  TorqueMagnitude peak_torque{0.08};
  double phase_shift = 0.35;  ///< cycle fraction: + torque peaks at shift + 0.25
  double second_harmonic_ratio = 0.0;
  double second_harmonic_shift = 0.0;
};

struct SplineProfileConfig {
  double extension_onset = 0.90;  ///< cycle fractions; 0 = heel strike
  double extension_peak = 0.05;
  double extension_offset = 0.30;
  TorqueMagnitude extension_peak_torque{0.10};  ///< applied in the extension direction
  double flexion_onset = 0.45;
  double flexion_peak = 0.60;
  double flexion_offset = 0.80;
  TorqueMagnitude flexion_peak_torque{0.08};  ///< applied in the flexion direction
};

struct DelayedFeedbackConfig {
  TorqueMagnitude gain{0.15};  ///< κ, per unit of y
  double delay_s = 0.25;       ///< Δt
};

struct BenchConfig {
  BenchProfile profile = BenchProfile::kConstant;
  double amplitude_nm = 1.0;
  double offset_nm = 0.0;
  double frequency_hz = 1.0;  ///< sine; chirp start
  double chirp_end_frequency_hz = 10.0;
  double chirp_duration_s = 10.0;
  double torque_max_nm = 3.0;  ///< bench mode's own lower limit
};

struct AssistConfig {
  StrategyKind strategy = StrategyKind::kZero;
  TorqueUnit torque_unit = TorqueUnit::kNmPerKg;  ///< of every strategy torque magnitude
  double ramp_in_s = 1.0;   ///< S5: ramp from zero on every entry and parameter change
  double ramp_out_s = 0.3;  ///< ramp to zero when assistance is withdrawn
  double min_phase_confidence = 0.6;
  bool bench_mode = false;
  HesaPhaseConfig hesa_phase;
  SplineProfileConfig spline_profile;
  DelayedFeedbackConfig delayed_feedback;
  BenchConfig bench;
  /// Which parameter set this is: 0 the device file's, else the sequence number of the operator
  /// command that set it (not a config key; shown per leg in the state).
  std::uint64_t revision = 0;
};
void describe(schema::Section& section, AssistConfig& config);

/// Cross-key checks the schema cannot express; returns an empty string when valid, else a
/// message naming the keys (start-up only).
std::string validate(const AssistConfig& config, double safety_ramp_time_s);

struct AssistState {
  std::array<double, kSideCount> gain{};   ///< ramp factors [0, 1]
  std::array<bool, kSideCount> pending{};  ///< a parameter change waits for this leg's stride
  double bench_time_s = 0.0;
  static constexpr std::size_t kDelayCapacity = 2048;
  /// History for delayed feedback: both hip angles (y = sin q_R − sin q_L is formed when read,
  /// so that strategies which do not use it pay no sine per tick) and whether both were valid.
  std::array<double, kDelayCapacity> delay_right_rad{};
  std::array<double, kDelayCapacity> delay_left_rad{};
  std::array<bool, kDelayCapacity> delay_valid{};
  std::size_t delay_head = 0;
  std::size_t delay_filled = 0;
};

class AssistController {
 public:
  /// `mass_kg` scales Nm/kg; `dt_s` is the control period.
  AssistController(const AssistConfig& config, double mass_kg, double dt_s);

  /// rt-safe. `enabled`: the mode is assist (the supervisor's decision of the previous tick
  /// and the operator's request). Writes the desired torque per side (Nm, + flexion).
  void step(const std::array<LegState, kSideCount>& legs, bool enabled,
            std::array<double, kSideCount>& torque_nm) noexcept;

  /// The two halves of step(), for per-leg measurement: begin_tick() records what the tick
  /// shares between the legs (delayed-feedback history, bench time); step_leg() is one leg.
  /// step() is begin_tick() then step_leg() for the left and the right leg. rt-safe.
  void begin_tick(const std::array<LegState, kSideCount>& legs, bool enabled) noexcept;
  double step_leg(Side side, const std::array<LegState, kSideCount>& legs, bool enabled) noexcept;

  /// Queues new parameters; each leg takes them at its next stride boundary (or at once while
  /// it assists with zero gain), then ramps in again (S5). Not rt-safe on a different strategy
  /// (no allocation either way: the config is plain data).
  void request_parameters(const AssistConfig& next) noexcept;

  /// Which config each leg runs now (tests and telemetry).
  const AssistConfig& active(Side side) const noexcept { return active_[index(side)]; }
  const AssistState& state() const noexcept { return state_; }
  double max_delay_s() const noexcept;

 private:
  struct RawTorque {
    double torque = 0.0;
    bool available = false;  ///< the strategy can assist this leg now (phase known, …)
  };
  /// Inline in step_leg(): the call, its register saves and the switch's setup are a large
  /// part of a strategy tick.
  [[gnu::always_inline]] inline RawTorque raw_torque(Side side,
                                                     const std::array<LegState, kSideCount>& legs,
                                                     double delayed_y) const noexcept;
  TorqueScale scale(const AssistConfig& c) const noexcept;
  /// Leg i takes the pending parameters (at its stride boundary) and ramps in again.
  [[gnu::noinline]] void take_pending(std::size_t i) noexcept;
  /// y(t − delay) = sin q_R − sin q_L, 0 while the history is short or was invalid then.
  [[gnu::noinline]] double delayed_output(std::size_t delay_ticks) const noexcept;
  std::size_t delay_ticks(const AssistConfig& c) const noexcept;

  std::array<AssistConfig, kSideCount> active_;
  std::array<std::size_t, kSideCount> active_delay_ticks_{};  ///< delay_ticks(active_[i])
  /// Gain change per tick of the ramps of active_[i]: dt / ramp_in_s, dt / ramp_out_s.
  std::array<double, kSideCount> active_ramp_in_step_{};
  std::array<double, kSideCount> active_ramp_out_step_{};
  /// scale(active_[i]): Nm from active_[i]'s torque unit and the wearer's mass.
  std::array<TorqueScale, kSideCount> active_scale_{};
  AssistConfig pending_;
  double mass_kg_;
  double dt_s_;
  AssistState state_;
};

}  // namespace hesa::controller

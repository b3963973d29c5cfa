#include "controller/assist_strategy.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"
#include "controller/assist_profiles.hpp"

namespace hesa::controller {

void describe(schema::Section& s, AssistConfig& c) {
  s.choice("strategy", c.strategy,
           {"zero", "hesa_phase", "spline_profile", "delayed_feedback", "bench"},
           "assist strategy (zero = transparent)", StrategyKind::kZero);
  s.choice("torque_unit", c.torque_unit, {"nm", "nm_per_kg"},
           "unit of every strategy torque magnitude: Nm, or Nm per kg of wearer mass",
           TorqueUnit::kNmPerKg);
  s.real("ramp_in_s", c.ramp_in_s, 0.5, 10.0,
         "S5: ramp from zero on every entry to assist and every parameter change", 1.0);
  s.real("ramp_out_s", c.ramp_out_s, 0.05, 5.0, "ramp to zero when assistance is withdrawn", 0.3);
  s.real("min_phase_confidence", c.min_phase_confidence, 0.0, 1.0,
         "gait phase confidence below which phase strategies give zero torque", 0.6);
  s.boolean("bench_mode", c.bench_mode,
            "allow bench profiles (constant, sine, chirp); never on a wearer", false);

  auto& h = s.section("hesa_phase", "tau = peak * (sin 2pi(phase - shift) + r2 sin 4pi(...))");
  h.real("peak_torque", c.hesa_phase.peak_torque.in_unit, 0.0, 30.0,
         "peak torque, in the unit of assist.torque_unit", 0.08);
  h.real("phase_shift", c.hesa_phase.phase_shift, 0.0, 1.0,
         "cycle fraction: flexion torque peaks at phase_shift + 0.25", 0.35);
  h.real("second_harmonic_ratio", c.hesa_phase.second_harmonic_ratio, -1.0, 1.0,
         "relative amplitude of the second harmonic", 0.0);
  h.real("second_harmonic_shift", c.hesa_phase.second_harmonic_shift, 0.0, 1.0,
         "cycle fraction shift of the second harmonic", 0.0);

  auto& p = s.section("spline_profile", "extension and flexion bursts over the gait cycle");
  auto& sp = c.spline_profile;
  p.real("extension_onset", sp.extension_onset, 0.0, 1.0, "extension burst start, cycle", 0.90);
  p.real("extension_peak", sp.extension_peak, 0.0, 1.0, "extension burst peak, cycle", 0.05);
  p.real("extension_offset", sp.extension_offset, 0.0, 1.0, "extension burst end, cycle", 0.30);
  p.real("extension_peak_torque", sp.extension_peak_torque.in_unit, 0.0, 30.0,
         "extension burst magnitude, in the unit of assist.torque_unit", 0.10);
  p.real("flexion_onset", sp.flexion_onset, 0.0, 1.0, "flexion burst start, cycle", 0.45);
  p.real("flexion_peak", sp.flexion_peak, 0.0, 1.0, "flexion burst peak, cycle", 0.60);
  p.real("flexion_offset", sp.flexion_offset, 0.0, 1.0, "flexion burst end, cycle", 0.80);
  p.real("flexion_peak_torque", sp.flexion_peak_torque.in_unit, 0.0, 30.0,
         "flexion burst magnitude, in the unit of assist.torque_unit", 0.08);

  auto& d = s.section("delayed_feedback", "tau_R = k y(t - dt), tau_L = -k y(t - dt)");
  d.real("gain", c.delayed_feedback.gain.in_unit, 0.0, 30.0,
         "kappa, in the unit of assist.torque_unit", 0.15);
  d.real("delay_s", c.delayed_feedback.delay_s, 0.0, 1.0, "delay of the feedback", 0.25);

  auto& b = s.section("bench", "bench profiles (bench_mode only)");
  b.choice("profile", c.bench.profile, {"constant", "sine", "chirp"}, "bench torque profile",
           BenchProfile::kConstant);
  b.real("amplitude_nm", c.bench.amplitude_nm, 0.0, 10.0, "amplitude", 1.0);
  b.real("offset_nm", c.bench.offset_nm, -10.0, 10.0, "constant part", 0.0);
  b.real("frequency_hz", c.bench.frequency_hz, 0.01, 50.0, "sine frequency, chirp start", 1.0);
  b.real("chirp_end_frequency_hz", c.bench.chirp_end_frequency_hz, 0.01, 100.0,
         "chirp end frequency", 10.0);
  b.real("chirp_duration_s", c.bench.chirp_duration_s, 0.1, 600.0, "chirp sweep time", 10.0);
  b.real("torque_max_nm", c.bench.torque_max_nm, 0.1, 5.0,
         "bench mode's own torque limit (below the safety limit)", 3.0);
}

std::string validate(const AssistConfig& c, double safety_ramp_time_s) {
  const auto kind = c.strategy;
  if (kind == StrategyKind::kBench && !c.bench_mode) {
    return "assist.strategy is 'bench' but assist.bench_mode is false: bench profiles are "
           "only allowed in bench mode";
  }
  if (c.ramp_in_s < safety_ramp_time_s) {
    return "assist.ramp_in_s (" + std::to_string(c.ramp_in_s) +
           " s) is shorter than safety.ramp_time_s (" + std::to_string(safety_ramp_time_s) +
           " s, S5)";
  }
  return {};
}

AssistController::AssistController(const AssistConfig& config, double mass_kg, double dt_s)
    : active_{config, config}, pending_(config), mass_kg_(mass_kg), dt_s_(dt_s) {
  active_delay_ticks_.fill(delay_ticks(config));
  active_ramp_in_step_.fill(dt_s_ / config.ramp_in_s);
  active_ramp_out_step_.fill(dt_s_ / config.ramp_out_s);
  active_scale_.fill(scale(config));
}

std::size_t AssistController::delay_ticks(const AssistConfig& c) const noexcept {
  return static_cast<std::size_t>(std::clamp(std::lround(c.delayed_feedback.delay_s / dt_s_), 0L,
                                             static_cast<long>(AssistState::kDelayCapacity - 1)));
}

double AssistController::max_delay_s() const noexcept {
  return static_cast<double>(AssistState::kDelayCapacity - 1) * dt_s_;
}

TorqueScale AssistController::scale(const AssistConfig& c) const noexcept {
  return {c.torque_unit, mass_kg_};
}

void AssistController::request_parameters(const AssistConfig& next) noexcept {
  pending_ = next;
  state_.pending = {true, true};
}

namespace {
/// The bench profiles' torque at bench time `t` (Nm, within the bench limit). Out of line: its
/// libm calls would otherwise make every strategy's tick save and restore registers.
[[gnu::noinline]] double bench_torque(const BenchConfig& b, double t) noexcept {
  double tau = b.offset_nm;
  switch (b.profile) {
    case BenchProfile::kConstant:
      tau += b.amplitude_nm;
      break;
    case BenchProfile::kSine:
      tau += b.amplitude_nm * std::sin(2.0 * kPi * b.frequency_hz * t);
      break;
    case BenchProfile::kChirp: {
      const double tt = std::fmod(t, b.chirp_duration_s);
      const double rate = (b.chirp_end_frequency_hz - b.frequency_hz) / b.chirp_duration_s;
      tau += b.amplitude_nm * std::sin(2.0 * kPi * (b.frequency_hz * tt + 0.5 * rate * tt * tt));
      break;
    }
  }
  return std::clamp(tau, -b.torque_max_nm, b.torque_max_nm);
}
}  // namespace

AssistController::RawTorque AssistController::raw_torque(
    Side side, const std::array<LegState, kSideCount>& legs, double delayed_y) const noexcept {
  const auto& c = active_[index(side)];
  const auto& leg = legs[index(side)];
  const TorqueScale& scale = active_scale_[index(side)];
  const auto kind = c.strategy;
  const bool phase_ok =
      leg.phase_valid && leg.walking && leg.phase_confidence >= c.min_phase_confidence;
  switch (kind) {
    case StrategyKind::kZero:
      return {0.0, true};
    case StrategyKind::kHesaPhase: {
      if (!phase_ok) return {0.0, false};
      const auto& h = c.hesa_phase;
      return {scale.nm(h.peak_torque) * phase_oscillator_shape(leg.gait_phase, h.phase_shift,
                                                               h.second_harmonic_ratio,
                                                               h.second_harmonic_shift),
              true};
    }
    case StrategyKind::kSplineProfile: {
      if (!phase_ok) return {0.0, false};
      const auto& sp = c.spline_profile;
      const double ext =
          burst_shape(leg.gait_phase, sp.extension_onset, sp.extension_peak, sp.extension_offset);
      const double flex =
          burst_shape(leg.gait_phase, sp.flexion_onset, sp.flexion_peak, sp.flexion_offset);
      return {scale.nm(
                  {flex * sp.flexion_peak_torque.in_unit - ext * sp.extension_peak_torque.in_unit}),
              true};
    }
    case StrategyKind::kDelayedFeedback: {
      const auto& l = legs[index(Side::kLeft)];
      const auto& r = legs[index(Side::kRight)];
      const bool ok =
          l.present && r.present && l.angles_valid && r.angles_valid && (l.walking || r.walking);
      if (!ok) return {0.0, false};
      const double tau = scale.nm(c.delayed_feedback.gain) * delayed_y;
      return {side == Side::kRight ? tau : -tau, true};
    }
    case StrategyKind::kBench:
      if (!c.bench_mode) return {0.0, false};
      return {bench_torque(c.bench, state_.bench_time_s), true};
  }
  return {0.0, false};
}

void AssistController::step(const std::array<LegState, kSideCount>& legs, bool enabled,
                            std::array<double, kSideCount>& torque_nm) noexcept {
  begin_tick(legs, enabled);
  for (std::size_t i = 0; i < kSideCount; ++i) {
    torque_nm[i] = step_leg(static_cast<Side>(i), legs, enabled);
  }
}

void AssistController::begin_tick(const std::array<LegState, kSideCount>& legs,
                                  bool enabled) noexcept {
  // Delayed-feedback history (always recorded, so a switch to it has a filled delay line).
  const auto& l = legs[index(Side::kLeft)];
  const auto& r = legs[index(Side::kRight)];
  state_.delay_right_rad[state_.delay_head] = r.hip_flexion_rad;
  state_.delay_left_rad[state_.delay_head] = l.hip_flexion_rad;
  state_.delay_valid[state_.delay_head] = l.angles_valid && r.angles_valid;
  state_.delay_head = (state_.delay_head + 1) % AssistState::kDelayCapacity;
  state_.delay_filled = std::min(state_.delay_filled + 1, AssistState::kDelayCapacity);
  state_.bench_time_s = enabled ? state_.bench_time_s + dt_s_ : 0.0;
}

// The two rare or strategy-specific parts of step_leg() are out of line: their libm calls would
// otherwise make every tick of every strategy save and restore registers.
void AssistController::take_pending(std::size_t i) noexcept {
  active_[i] = pending_;
  active_delay_ticks_[i] = delay_ticks(pending_);
  active_ramp_in_step_[i] = dt_s_ / pending_.ramp_in_s;
  active_ramp_out_step_[i] = dt_s_ / pending_.ramp_out_s;
  active_scale_[i] = scale(pending_);
  state_.pending[i] = false;
  state_.gain[i] = 0.0;  // S5: ramp in again after every parameter change
}

double AssistController::delayed_output(std::size_t delay) const noexcept {
  if (state_.delay_filled <= delay) return 0.0;
  const std::size_t at =
      (state_.delay_head + AssistState::kDelayCapacity - 1 - delay) % AssistState::kDelayCapacity;
  if (!state_.delay_valid[at]) return 0.0;
  return std::sin(state_.delay_right_rad[at]) - std::sin(state_.delay_left_rad[at]);
}

double AssistController::step_leg(Side side, const std::array<LegState, kSideCount>& legs,
                                  bool enabled) noexcept {
  const std::size_t i = index(side);
  // New parameters at this leg's stride boundary, or at once while its gain is zero.
  if (state_.pending[i] && (legs[i].heel_strike || state_.gain[i] == 0.0)) take_pending(i);
  const auto& c = active_[i];
  const double delayed =
      c.strategy == StrategyKind::kDelayedFeedback ? delayed_output(active_delay_ticks_[i]) : 0.0;
  const RawTorque rt = legs[i].present ? raw_torque(side, legs, delayed) : RawTorque{};
  const double raw = rt.torque;
  const bool active = enabled && rt.available && std::isfinite(raw);
  if (!enabled || !legs[i].present || !std::isfinite(raw)) {
    state_.gain[i] = 0.0;  // withdrawn: re-entry ramps in from zero (S5)
  } else if (active) {
    state_.gain[i] = std::min(1.0, state_.gain[i] + active_ramp_in_step_[i]);
  } else {
    // The strategy cannot assist (phase unknown, not walking): its torque is zero at once
    // (the supervisor's rate limit S4 bounds the drop) and the gain ramps out, so that a
    // return of the phase within ramp_out_s resumes smoothly, and from zero after that.
    state_.gain[i] = std::max(0.0, state_.gain[i] - active_ramp_out_step_[i]);
  }
  return active ? state_.gain[i] * raw : 0.0;
}

}  // namespace hesa::controller

#include "estimation/adaptive_oscillator.hpp"

#include <algorithm>
#include <cmath>

#include "common/series_trig.hpp"
#include "common/units.hpp"

namespace hesa::estimation {

namespace {
/// Largest phase step (rad per tick) whose sine and cosine are taken from the series.
constexpr double kMaxRotationStep = kSmallAngleMaxRad;

/// Rotates (sin φ, cos φ) by `step` rad, |step| ≤ kMaxRotationStep (sin/cos of the step from
/// the series, common/series_trig.hpp; the shorter one for the usual steps of a few
/// hundredths of a radian).
inline void rotate_by_step(double step, double& sin_phase, double& cos_phase) noexcept {
  double sin_step;
  double cos_step;
  if (std::abs(step) <= kTinyAngleMaxRad) {
    sin_cos_tiny_angle(step, sin_step, cos_step);
  } else {
    sin_cos_small_angle(step, sin_step, cos_step);
  }
  const double sp = sin_phase;
  const double cp = cos_phase;
  sin_phase = sp * cos_step + cp * sin_step;
  cos_phase = cp * cos_step - sp * sin_step;
}

/// The slow path of a phase step: the phase wrapped (one step moves it by far less than a turn,
/// so one subtraction or addition suffices, exact as fmod is; fmod stays for anything larger),
/// or the step was too large to rotate by. Returns the phase in [0, 2π) and sets its sin/cos
/// exactly, so that the rounding of the rotations never accumulates over more than one turn.
/// Out of line: the libm calls would otherwise make the compiler keep the whole update loop's
/// values on the stack.
[[gnu::noinline]] double wrap_exactly(double phase, double& sin_phase,
                                      double& cos_phase) noexcept {
  constexpr double kTwoPi = 2.0 * kPi;
  if (phase >= kTwoPi) {
    phase -= kTwoPi;
  } else if (phase < 0.0) {
    phase += kTwoPi;
  }
  if (!(phase >= 0.0 && phase < kTwoPi)) {
    phase = std::fmod(phase, kTwoPi);
    if (phase < 0.0) phase += kTwoPi;
  }
  sin_phase = std::sin(phase);
  cos_phase = std::cos(phase);
  return phase;
}
}  // namespace

void describe(schema::Section& s, AdaptiveOscillatorConfig& c) {
  s.integer("harmonics", c.harmonics, 1, static_cast<std::int64_t>(kMaxOscillatorHarmonics),
            "number of harmonic oscillators learning the hip trajectory", 3);
  s.real("phase_gain", c.phase_gain, 0.1, 100.0, "coupling gain of the phases (nu_phi)", 12.0);
  s.real("frequency_gain", c.frequency_gain, 0.1, 100.0,
         "adaptation gain of the frequency (nu_omega)", 12.0);
  s.real("amplitude_gain", c.amplitude_gain, 0.1, 100.0,
         "adaptation gain of the amplitudes (nu_a)", 4.0);
  s.real("initial_frequency_hz", c.initial_frequency_hz, 0.3, 2.0,
         "stride frequency the oscillators start from", 0.9);
  s.real("min_frequency_hz", c.min_frequency_hz, 0.1, 1.0, "lowest stride frequency", 0.3);
  s.real("max_frequency_hz", c.max_frequency_hz, 1.0, 4.0, "highest stride frequency", 2.0);
  s.require_less("min_frequency_hz", "max_frequency_hz");
}

AdaptiveOscillator::AdaptiveOscillator(const AdaptiveOscillatorConfig& config)
    : config_(config),
      n_(static_cast<std::size_t>(
          std::clamp<std::int64_t>(config.harmonics, 1, kMaxOscillatorHarmonics))),
      min_omega_rad_s_(2.0 * kPi * config.min_frequency_hz),
      max_omega_rad_s_(2.0 * kPi * config.max_frequency_hz) {
  reset();
}

void AdaptiveOscillator::reset() noexcept {
  state_ = AdaptiveOscillatorState{};
  state_.omega_rad_s = 2.0 * kPi * config_.initial_frequency_hz;
  for (std::size_t i = 0; i < n_; ++i) state_.amplitude_rad[i] = 0.01;
  refresh();
}

void AdaptiveOscillator::set_state(const AdaptiveOscillatorState& s) noexcept {
  state_ = s;
  refresh();
}

void AdaptiveOscillator::refresh() noexcept {
  double estimate = state_.offset_rad;
  double amplitude_sum = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    sin_phase_[i] = std::sin(state_.phase_rad[i]);
    cos_phase_[i] = std::cos(state_.phase_rad[i]);
    estimate += state_.amplitude_rad[i] * sin_phase_[i];
    amplitude_sum += std::abs(state_.amplitude_rad[i]);
  }
  state_.estimate_rad = estimate;
  amplitude_sum_ = amplitude_sum;
}

double AdaptiveOscillator::fundamental_phase() const noexcept {
  return state_.phase_rad[0] / (2.0 * kPi);
}

void AdaptiveOscillator::correct_frequency(double frequency_hz, double weight) noexcept {
  if (!std::isfinite(frequency_hz) || !(frequency_hz > 0.0)) return;
  const double w = std::clamp(weight, 0.0, 1.0);
  state_.omega_rad_s = std::clamp(
      state_.omega_rad_s + w * (2.0 * kPi * frequency_hz - state_.omega_rad_s), min_omega_rad_s_,
      max_omega_rad_s_);
}

void AdaptiveOscillator::seed(double centre_rad, double amplitude_rad) noexcept {
  if (!std::isfinite(centre_rad) || !std::isfinite(amplitude_rad) || !(amplitude_rad > 0.0)) return;
  auto& s = state_;
  s.offset_rad = centre_rad;
  for (std::size_t i = 0; i < n_; ++i) {
    s.phase_rad[i] = std::fmod(static_cast<double>(i + 1) * 0.5 * kPi, 2.0 * kPi);
    s.amplitude_rad[i] = i == 0 ? amplitude_rad : 0.01;
  }
  refresh();
}

void AdaptiveOscillator::update(double q, double dt_s) noexcept {
  if (!std::isfinite(q) || !(dt_s > 0.0)) return;
  update_checked(q, dt_s);
}

void AdaptiveOscillator::update_checked(double q, double dt_s) noexcept {
  auto& s = state_;
  const double e = q - s.estimate_rad;
  s.error_rad = e;
  const double coupling = e / std::max(amplitude_sum_, 1e-3);
  const double omega_step = config_.frequency_gain * coupling * cos_phase_[0];
  const double phase_coupling = config_.phase_gain * coupling;
  const double amplitude_step = dt_s * config_.amplitude_gain * e;
  constexpr double kTwoPi = 2.0 * kPi;
  // a_0 first, so that θ̂ is summed in the same pass, in the order a_0 + a_1 sin φ_1 + …
  s.offset_rad += amplitude_step;
  double estimate = s.offset_rad;
  double harmonic = 1.0;
  double amplitude_sum = 0.0;  // Σ|a_i| of the new amplitudes, for the next tick's coupling
  for (std::size_t i = 0; i < n_; ++i, harmonic += 1.0) {
    const double phase_rate = harmonic * s.omega_rad_s + phase_coupling * cos_phase_[i];
    s.amplitude_rad[i] += amplitude_step * sin_phase_[i];
    const double step = dt_s * phase_rate;
    double phase = s.phase_rad[i] + step;
    if (std::abs(step) <= kMaxRotationStep && phase >= 0.0 && phase < kTwoPi) {
      // sin/cos of the new phase: the old ones rotated by the (small) step (rotate_by_step)
      // instead of two libm calls per harmonic and tick.
      rotate_by_step(step, sin_phase_[i], cos_phase_[i]);
    } else {
      phase = wrap_exactly(phase, sin_phase_[i], cos_phase_[i]);
    }
    s.phase_rad[i] = phase;
    estimate += s.amplitude_rad[i] * sin_phase_[i];
    amplitude_sum += std::abs(s.amplitude_rad[i]);
  }
  amplitude_sum_ = amplitude_sum;
  s.omega_rad_s = std::clamp(s.omega_rad_s + dt_s * omega_step, min_omega_rad_s_,
                             max_omega_rad_s_);
  s.estimate_rad = estimate;
}

double AdaptiveOscillator::predict(double ahead_s) const noexcept {
  double estimate = state_.offset_rad;
  for (std::size_t i = 0; i < n_; ++i) {
    const double harmonic = static_cast<double>(i + 1);
    estimate += state_.amplitude_rad[i] *
                std::sin(state_.phase_rad[i] + harmonic * state_.omega_rad_s * ahead_s);
  }
  return estimate;
}

}  // namespace hesa::estimation

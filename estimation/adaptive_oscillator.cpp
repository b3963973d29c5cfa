#include "estimation/adaptive_oscillator.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hesa::estimation {

namespace {
/// Largest phase step (rad per tick) whose sine and cosine are taken from the series.
constexpr double kMaxRotationStep = 0.25;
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
  for (std::size_t i = 0; i < n_; ++i) {
    sin_phase_[i] = std::sin(state_.phase_rad[i]);
    cos_phase_[i] = std::cos(state_.phase_rad[i]);
    estimate += state_.amplitude_rad[i] * sin_phase_[i];
  }
  state_.estimate_rad = estimate;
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
  auto& s = state_;
  double sum_a = 0.0;
  for (std::size_t i = 0; i < n_; ++i) sum_a += std::abs(s.amplitude_rad[i]);
  sum_a = std::max(sum_a, 1e-3);
  const double e = q - s.estimate_rad;
  s.error_rad = e;
  const double coupling = e / sum_a;
  const double omega_step = config_.frequency_gain * coupling * cos_phase_[0];
  constexpr double kTwoPi = 2.0 * kPi;
  for (std::size_t i = 0; i < n_; ++i) {
    const double harmonic = static_cast<double>(i + 1);
    const double phase_rate =
        harmonic * s.omega_rad_s + config_.phase_gain * coupling * cos_phase_[i];
    s.amplitude_rad[i] += dt_s * config_.amplitude_gain * e * sin_phase_[i];
    // Wrap to [0, 2π): one step moves the phase by far less than a turn, so one subtraction
    // or addition suffices (exact, as fmod is); fmod stays for anything larger.
    const double step = dt_s * phase_rate;
    double phase = s.phase_rad[i] + step;
    bool exact = false;
    if (phase >= kTwoPi) {
      phase -= kTwoPi;
      exact = true;
    } else if (phase < 0.0) {
      phase += kTwoPi;
      exact = true;
    }
    if (!(phase >= 0.0 && phase < kTwoPi)) {
      phase = std::fmod(phase, kTwoPi);
      if (phase < 0.0) phase += kTwoPi;
    }
    s.phase_rad[i] = phase;
    // sin/cos of the new phase: the old ones rotated by the (small) step, whose sine and cosine
    // are Taylor series to the 11th / 12th power (truncation < 1e-17 for |step| ≤ 0.25), instead of
    // two libm calls per harmonic and tick. Recomputed exactly at every turn of the phase (so
    // the rounding of the rotations never accumulates over more than one turn) and for a large
    // step.
    if (exact || !(std::abs(step) <= kMaxRotationStep)) {
      sin_phase_[i] = std::sin(phase);
      cos_phase_[i] = std::cos(phase);
    } else {
      const double d2 = step * step;
      const double sin_step =
          step * (1.0 + d2 * (-1.0 / 6.0 +
                              d2 * (1.0 / 120.0 +
                                    d2 * (-1.0 / 5040.0 +
                                          d2 * (1.0 / 362880.0 + d2 * (-1.0 / 39916800.0))))));
      const double cos_step =
          1.0 + d2 * (-0.5 + d2 * (1.0 / 24.0 +
                                   d2 * (-1.0 / 720.0 +
                                         d2 * (1.0 / 40320.0 +
                                               d2 * (-1.0 / 3628800.0 + d2 / 479001600.0)))));
      const double sp = sin_phase_[i];
      const double cp = cos_phase_[i];
      sin_phase_[i] = sp * cos_step + cp * sin_step;
      cos_phase_[i] = cp * cos_step - sp * sin_step;
    }
  }
  s.offset_rad += dt_s * config_.amplitude_gain * e;
  s.omega_rad_s = std::clamp(s.omega_rad_s + dt_s * omega_step, min_omega_rad_s_,
                             max_omega_rad_s_);
  double estimate = s.offset_rad;
  for (std::size_t i = 0; i < n_; ++i) estimate += s.amplitude_rad[i] * sin_phase_[i];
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

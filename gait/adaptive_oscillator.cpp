#include "gait/adaptive_oscillator.hpp"

#include <algorithm>
#include <cmath>

#include "common/double_pair.hpp"
#include "common/series_trig.hpp"
#include "common/units.hpp"
#include "gait/gait_events.hpp"

namespace hesa::gait {

namespace {
/// Largest phase step (rad per tick) whose sine and cosine are taken from the series.
constexpr double kMaxRotationStep = kSmallAngleMaxRad;
constexpr double kTwoPi = 2.0 * kPi;

/// The exact path of a phase step: the phase wrapped (one step moves it by far less than a
/// turn, so one subtraction or addition suffices, exact as fmod is; fmod stays for anything
/// larger). Returns the phase in [0, 2π) and sets its sin/cos exactly (libm), so that the
/// rounding of the rotations never accumulates over more than one turn.
double wrap_exactly(double phase, double& sin_phase, double& cos_phase) noexcept {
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

/// The slow path of a tick, one oscillator at a time: taken when a phase left [0, 2π) (a wrap,
/// once per turn of each harmonic) or a step exceeds the short series' range. For each: sin/cos
/// of the old phase rotated by its step (the series for |step| ≤ kMaxRotationStep), or, after
/// a wrap or a larger step, the phase wrapped with its sin/cos set exactly. `phase` holds the
/// new phases, `sin_phase`/`cos_phase` the old sines/cosines on entry. Returns θ̂ = a_0 +
/// Σ a_i sin φ_i. Out of line: its libm calls would otherwise make the compiler keep the packed
/// update's values on the stack.
[[gnu::noinline]] double rotate_or_wrap(
    std::size_t count, const double* step, double offset,
    std::array<double, kMaxOscillatorHarmonics>& phase,
    const std::array<double, kMaxOscillatorHarmonics>& amplitude,
    std::array<double, kMaxOscillatorHarmonics>& sin_phase,
    std::array<double, kMaxOscillatorHarmonics>& cos_phase) noexcept {
  double estimate = offset;
  for (std::size_t i = 0; i < count; ++i) {
    const double magnitude = std::abs(step[i]);
    if (magnitude <= kMaxRotationStep && phase[i] >= 0.0 && phase[i] < kTwoPi) {
      double sin_step;
      double cos_step;
      if (magnitude <= kTinyAngleMaxRad) {
        sin_cos_tiny_angle(step[i], sin_step, cos_step);
      } else {
        sin_cos_small_angle(step[i], sin_step, cos_step);
      }
      const double sp = sin_phase[i];
      const double cp = cos_phase[i];
      sin_phase[i] = sp * cos_step + cp * sin_step;
      cos_phase[i] = cp * cos_step - sp * sin_step;
    } else {
      phase[i] = wrap_exactly(phase[i], sin_phase[i], cos_phase[i]);
    }
    estimate += amplitude[i] * sin_phase[i];
  }
  return estimate;
}
}  // namespace

void describe(schema::Section& s, AdaptiveOscillatorConfig& c) {
  s.integer("harmonics", c.harmonics, 1, static_cast<std::int64_t>(kMaxOscillatorHarmonics),
            "number of harmonic oscillators learning the hip trajectory", 3);
  s.real("phase_gain", c.phase_gain, 0.1, 100.0, "coupling gain of the phases (nu_phi)", 12.0);
  s.real("frequency_gain", c.frequency_gain, 0.1, 100.0,
         "adaptation gain of the frequency (nu_omega)", 12.0);
  s.real("amplitude_gain", c.amplitude_gain, 0.1, 100.0, "adaptation gain of the amplitudes (nu_a)",
         4.0);
  s.real("initial_frequency_hz", c.initial_frequency_hz, 0.3, 2.0,
         "stride frequency the oscillators start from", 0.9);
  s.real("min_frequency_hz", c.min_frequency_hz, 0.0, 1.0,
         "lowest stride frequency; 0: 1 / gait.events.stride_period_max_s (at most that when "
         "given)",
         0.0);
  s.real("max_frequency_hz", c.max_frequency_hz, 0.0, 4.0,
         "highest stride frequency; 0: 1 / gait.events.stride_period_min_s (at least that when "
         "given)",
         0.0);
}

AdaptiveOscillator::AdaptiveOscillator(const AdaptiveOscillatorConfig& config)
    : config_(config),
      n_(static_cast<std::size_t>(
          std::clamp<std::int64_t>(config.harmonics, 1, kMaxOscillatorHarmonics))),
      min_omega_rad_s_(2.0 * kPi *
                       (config.min_frequency_hz > 0.0 ? config.min_frequency_hz
                                                      : 1.0 / kDefaultStridePeriodMaxS)),
      max_omega_rad_s_(2.0 * kPi *
                       (config.max_frequency_hz > 0.0 ? config.max_frequency_hz
                                                      : 1.0 / kDefaultStridePeriodMinS)) {
  for (std::size_t i = 0; i < n_; ++i) {
    harmonic_[i] = static_cast<double>(i + 1);
  }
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
  for (std::size_t i = n_; i < kMaxOscillatorHarmonics; ++i) {
    state_.phase_rad[i] = 0.0;
    state_.amplitude_rad[i] = 0.0;
  }
  double estimate = state_.offset_rad;
  double amplitude_sum = 0.0;
  for (std::size_t i = 0; i < kMaxOscillatorHarmonics; ++i) {
    sin_phase_[i] = i < n_ ? std::sin(state_.phase_rad[i]) : 0.0;
    cos_phase_[i] = i < n_ ? std::cos(state_.phase_rad[i]) : 0.0;
    estimate += state_.amplitude_rad[i] * sin_phase_[i];
    amplitude_sum += std::abs(state_.amplitude_rad[i]);
  }
  state_.estimate_rad = estimate;
  inverse_amplitude_sum_ = 1.0 / std::max(amplitude_sum, 1e-3);
}

void AdaptiveOscillator::correct_frequency(double frequency_hz, double weight) noexcept {
  if (!std::isfinite(frequency_hz) || !(frequency_hz > 0.0)) return;
  const double w = std::clamp(weight, 0.0, 1.0);
  state_.omega_rad_s =
      std::clamp(state_.omega_rad_s + w * (2.0 * kPi * frequency_hz - state_.omega_rad_s),
                 min_omega_rad_s_, max_omega_rad_s_);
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

template <std::size_t Pairs>
void AdaptiveOscillator::update_pairs(double q, double dt_s) noexcept {
  static_assert(Pairs >= 1 && Pairs <= kPairs);
  auto& s = state_;
  const double e = q - s.estimate_rad;
  s.error_rad = e;
  const double coupling = e * inverse_amplitude_sum_;
  const double omega_step = config_.frequency_gain * coupling * cos_phase_[0];
  const double amplitude_step = dt_s * config_.amplitude_gain * e;
  const double phase_coupling = config_.phase_gain * coupling;
  const double omega = s.omega_rad_s;
  s.offset_rad += amplitude_step;
  // Two oscillators at a time (the unused one of an odd N, and those above N, have harmonic 0,
  // amplitude 0, phase 0 and sine and cosine 0: their step is exactly 0 and the rotation keeps
  // them so), with the sine and cosine of the old phases:
  //   a_i += dt·ν_a·e·sin φ_i,  φ_i += dt·(i·ω + ν_φ·e/Σ|a|·cos φ_i),
  // then sin/cos φ_i rotated by the step.
  std::array<DoublePair, Pairs> sin_old;
  std::array<DoublePair, Pairs> cos_old;
  std::array<DoublePair, Pairs> amplitude;
  std::array<DoublePair, Pairs> step;
  std::array<DoublePair, Pairs> phase;
  // Bit 2p + l: lane l of pair p stays on the fast path — its step within the short series and
  // its phase still in [0, 2π) (a NaN fails both, as it does in the exact path's tests).
  unsigned fast_lanes = 0;
  DoublePair amplitude_sum = {0.0, 0.0};  // Σ|a_i| of the new amplitudes, for the next tick
  for (std::size_t p = 0; p < Pairs; ++p) {
    const std::size_t i = 2 * p;
    sin_old[p] = load_pair(&sin_phase_[i]);
    cos_old[p] = load_pair(&cos_phase_[i]);
    amplitude[p] = load_pair(&s.amplitude_rad[i]) + amplitude_step * sin_old[p];
    store_pair(&s.amplitude_rad[i], amplitude[p]);
    amplitude_sum += abs_pair(amplitude[p]);
    const DoublePair phase_rate = load_pair(&harmonic_[i]) * omega + phase_coupling * cos_old[p];
    step[p] = dt_s * phase_rate;
    phase[p] = load_pair(&s.phase_rad[i]) + step[p];
    store_pair(&s.phase_rad[i], phase[p]);
    constexpr DoublePair kZeroPair = {0.0, 0.0};
    constexpr DoublePair kTwoPiPair = {kTwoPi, kTwoPi};
    constexpr DoublePair kTinyStepPair = {kTinyAngleMaxRad, kTinyAngleMaxRad};
    fast_lanes |= (lanes_less_equal(kZeroPair, phase[p]) & lanes_less(phase[p], kTwoPiPair) &
                   lanes_less_equal(abs_pair(step[p]), kTinyStepPair))
                  << (2 * p);
  }
  constexpr unsigned kAllLanes = (1u << (2 * Pairs)) - 1;
  if (fast_lanes == kAllLanes) [[likely]] {
    // Every step within the short series (steps of a few hundredths of a radian), no wrap.
    DoublePair estimate = {0.0, 0.0};
    for (std::size_t p = 0; p < Pairs; ++p) {
      const std::size_t i = 2 * p;
      DoublePair sin_step;
      DoublePair cos_step;
      sin_cos_tiny_angle(step[p], sin_step, cos_step);
      const DoublePair sin_new = sin_old[p] * cos_step + cos_old[p] * sin_step;
      const DoublePair cos_new = cos_old[p] * cos_step - sin_old[p] * sin_step;
      store_pair(&sin_phase_[i], sin_new);
      store_pair(&cos_phase_[i], cos_new);
      estimate += amplitude[p] * sin_new;
    }
    s.estimate_rad = s.offset_rad + lane_sum(estimate);
  } else {
    alignas(16) std::array<double, 2 * Pairs> steps;
    for (std::size_t p = 0; p < Pairs; ++p) store_pair(&steps[2 * p], step[p]);
    s.estimate_rad = rotate_or_wrap(2 * Pairs, steps.data(), s.offset_rad, s.phase_rad,
                                    s.amplitude_rad, sin_phase_, cos_phase_);
  }
  inverse_amplitude_sum_ = 1.0 / std::max(lane_sum(amplitude_sum), 1e-3);
  s.omega_rad_s = std::clamp(omega + dt_s * omega_step, min_omega_rad_s_, max_omega_rad_s_);
}

template void AdaptiveOscillator::update_pairs<1>(double, double) noexcept;
template void AdaptiveOscillator::update_pairs<2>(double, double) noexcept;
template void AdaptiveOscillator::update_pairs<3>(double, double) noexcept;

double AdaptiveOscillator::predict(double ahead_s) const noexcept {
  double estimate = state_.offset_rad;
  for (std::size_t i = 0; i < n_; ++i) {
    const double harmonic = static_cast<double>(i + 1);
    estimate += state_.amplitude_rad[i] *
                std::sin(state_.phase_rad[i] + harmonic * state_.omega_rad_s * ahead_s);
  }
  return estimate;
}

}  // namespace hesa::gait

// Adaptive oscillators learning the hip trajectory (Righetti; Ronsse et al. 2011; Yan et al.
// 2017; REFERENCE.md §4): a bank of oscillators at i·ω, i = 0…N, fed the error between the
// measured and reconstructed hip angle. They lock onto the stride frequency within a few
// strides and reconstruct — and predict ahead — the hip angle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "common/schema.hpp"
#include "common/units.hpp"

namespace hesa::gait {

inline constexpr std::size_t kMaxOscillatorHarmonics = 6;

struct AdaptiveOscillatorConfig {
  std::int64_t harmonics = 3;         ///< N (oscillators 1…N plus the offset a_0)
  double phase_gain = 12.0;           ///< ν_φ
  double frequency_gain = 12.0;       ///< ν_ω
  double amplitude_gain = 4.0;        ///< ν_a
  double initial_frequency_hz = 0.9;  ///< ω at start, /2π
  /// The band of ω/2π; 0: derived from the gait events' stride window
  /// (1 / gait.events.stride_period_max_s, 1 / stride_period_min_s: GaitPhaseEstimator), for
  /// a bare oscillator from the default window (kDefaultStridePeriodMaxS / MinS).
  double min_frequency_hz = 0.0;
  double max_frequency_hz = 0.0;
};
void describe(schema::Section& section, AdaptiveOscillatorConfig& config);

struct AdaptiveOscillatorState {
  double omega_rad_s = 0.0;
  double offset_rad = 0.0;  ///< a_0
  /// φ_i (wrapped to [0, 2π)); entries i ≥ N are 0 (as are their amplitudes).
  alignas(16) std::array<double, kMaxOscillatorHarmonics> phase_rad{};
  alignas(16) std::array<double, kMaxOscillatorHarmonics> amplitude_rad{};
  double estimate_rad = 0.0;  ///< θ̂
  double error_rad = 0.0;     ///< θ − θ̂
};

class AdaptiveOscillator {
 public:
  explicit AdaptiveOscillator(const AdaptiveOscillatorConfig& config);
  /// rt-safe.
  void update(double hip_flexion_rad, double dt_s) noexcept;
  /// rt-safe. update() for a caller that has already checked the angle finite and dt_s > 0.
  /// Inline: the caller branches straight to the update for the configured number of pairs.
  void update_checked(double hip_flexion_rad, double dt_s) noexcept {
    if (n_ <= 2) {
      update_pairs<1>(hip_flexion_rad, dt_s);
    } else if (n_ <= 4) {
      update_pairs<2>(hip_flexion_rad, dt_s);
    } else {
      update_pairs<3>(hip_flexion_rad, dt_s);
    }
  }
  /// rt-safe. θ̂ predicted `ahead_s` into the future.
  double predict(double ahead_s) const noexcept;
  void reset() noexcept;
  /// rt-safe. Moves ω by `weight` ∈ [0, 1] of the way to 2π·`frequency_hz` (clamped to the
  /// configured band): the stride frequency measured from the gait events.
  void correct_frequency(double frequency_hz, double weight) noexcept;
  /// rt-safe. Warm start at a maximum-flexion event: offset a_0 = `centre_rad`, fundamental
  /// amplitude `amplitude_rad` at phase π/2 (its maximum), the harmonics small and in phase.
  void seed(double centre_rad, double amplitude_rad) noexcept;
  /// Phase of the fundamental oscillator, [0, 1). rt-safe.
  double fundamental_phase() const noexcept {
    // φ_1 ∈ [0, 2π) times 1/2π (a multiply, not a division: rounding only); the min keeps a φ_1
    // just below 2π, whose product may round up to 1, inside [0, 1).
    constexpr double kTurnsPerRad = 1.0 / (2.0 * kPi);
    constexpr double kBelowOne = 1.0 - 0x1p-53;
    const double turns = state_.phase_rad[0] * kTurnsPerRad;
    return turns < kBelowOne ? turns : kBelowOne;
  }
  const AdaptiveOscillatorState& state() const noexcept { return state_; }
  void set_state(const AdaptiveOscillatorState& s) noexcept;

 private:
  /// Harmonics are processed as packed pairs (i = 2p, 2p + 1): N = 1…6 is 1…3 pairs.
  static constexpr std::size_t kPairs = (kMaxOscillatorHarmonics + 1) / 2;
  /// update_checked() for `Pairs` pairs of harmonics (unrolled: every value in registers).
  template <std::size_t Pairs>
  void update_pairs(double hip_flexion_rad, double dt_s) noexcept;
  /// θ̂ from the state, sin/cos of every phase and 1/Σ|a_i| for the next update; the entries
  /// i ≥ N set to zero (phase, amplitude, sine and cosine), so that they stay zero.
  void refresh() noexcept;
  AdaptiveOscillatorConfig config_;
  std::size_t n_;
  double min_omega_rad_s_;
  double max_omega_rad_s_;
  AdaptiveOscillatorState state_;
  alignas(16) std::array<double, kMaxOscillatorHarmonics> sin_phase_{};  ///< sin φ_i of state_
  /// cos φ_i of state_ (0 for i ≥ N, which keeps those oscillators' coupling term 0)
  alignas(16) std::array<double, kMaxOscillatorHarmonics> cos_phase_{};
  /// i + 1 for i < N, 0 above: the multiple of ω of each oscillator (0 holds an unused one still).
  alignas(16) std::array<double, kMaxOscillatorHarmonics> harmonic_{};
  /// 1 / max(Σ|a_i|, 1e-3) of state_ (the coupling's normalisation), computed at the end of a
  /// tick so that the next tick multiplies instead of dividing at the start of its chain.
  double inverse_amplitude_sum_ = 0.0;
};

}  // namespace hesa::gait

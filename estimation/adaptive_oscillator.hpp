// Adaptive oscillators learning the hip trajectory (Righetti; Ronsse et al. 2011; Yan et al.
// 2017; REFERENCE.md §4): a bank of oscillators at i·ω, i = 0…N, fed the error between the
// measured and reconstructed hip angle. They lock onto the stride frequency within a few
// strides and reconstruct — and predict ahead — the hip angle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "common/schema.hpp"

namespace hesa::estimation {

inline constexpr std::size_t kMaxOscillatorHarmonics = 6;

struct AdaptiveOscillatorConfig {
  std::int64_t harmonics = 3;         ///< N (oscillators 1…N plus the offset a_0)
  double phase_gain = 12.0;           ///< ν_φ
  double frequency_gain = 12.0;       ///< ν_ω
  double amplitude_gain = 4.0;        ///< ν_a
  double initial_frequency_hz = 0.9;  ///< ω at start, /2π
  double min_frequency_hz = 0.3;
  double max_frequency_hz = 2.0;
};
void describe(schema::Section& section, AdaptiveOscillatorConfig& config);

struct AdaptiveOscillatorState {
  double omega_rad_s = 0.0;
  double offset_rad = 0.0;                                  ///< a_0
  std::array<double, kMaxOscillatorHarmonics> phase_rad{};  ///< φ_i (wrapped to [0, 2π))
  std::array<double, kMaxOscillatorHarmonics> amplitude_rad{};
  double estimate_rad = 0.0;  ///< θ̂
  double error_rad = 0.0;     ///< θ − θ̂
};

class AdaptiveOscillator {
 public:
  explicit AdaptiveOscillator(const AdaptiveOscillatorConfig& config);
  /// rt-safe.
  void update(double hip_flexion_rad, double dt_s) noexcept;
  /// rt-safe. update() for a caller that has already checked the angle finite and dt_s > 0.
  void update_checked(double hip_flexion_rad, double dt_s) noexcept;
  /// rt-safe. θ̂ predicted `ahead_s` into the future.
  double predict(double ahead_s) const noexcept;
  void reset() noexcept;
  /// rt-safe. Moves ω by `weight` ∈ [0, 1] of the way to 2π·`frequency_hz` (clamped to the
  /// configured band): the stride frequency measured from the gait events.
  void correct_frequency(double frequency_hz, double weight) noexcept;
  /// rt-safe. Warm start at a maximum-flexion event: offset a_0 = `centre_rad`, fundamental
  /// amplitude `amplitude_rad` at phase π/2 (its maximum), the harmonics small and in phase.
  void seed(double centre_rad, double amplitude_rad) noexcept;
  /// Phase of the fundamental oscillator, [0, 1).
  double fundamental_phase() const noexcept;
  const AdaptiveOscillatorState& state() const noexcept { return state_; }
  void set_state(const AdaptiveOscillatorState& s) noexcept;

 private:
  /// θ̂ from the state, and sin/cos of every phase for the next update.
  void refresh() noexcept;
  AdaptiveOscillatorConfig config_;
  std::size_t n_;
  double min_omega_rad_s_;
  double max_omega_rad_s_;
  AdaptiveOscillatorState state_;
  std::array<double, kMaxOscillatorHarmonics> sin_phase_{};  ///< sin φ_i of state_
  std::array<double, kMaxOscillatorHarmonics> cos_phase_{};  ///< cos φ_i of state_
  double amplitude_sum_ = 0.0;  ///< Σ|a_i| of state_ (the coupling's normalisation)
};

}  // namespace hesa::estimation

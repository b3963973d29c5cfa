// A scalar function of time carried with its first two time derivatives (second-order forward
// differentiation). The simulated wearer builds every angle and position from Jets, so angular
// velocity, angular acceleration and linear acceleration come out analytically, not by
// differencing.
#pragma once

#include <cmath>

namespace hesa::sim {

struct Jet {
  double value = 0.0;
  double rate = 0.0;   ///< d/dt
  double accel = 0.0;  ///< d²/dt²

  static constexpr Jet constant(double v) noexcept { return {v, 0.0, 0.0}; }
};

constexpr Jet operator+(Jet a, Jet b) noexcept {
  return {a.value + b.value, a.rate + b.rate, a.accel + b.accel};
}
constexpr Jet operator-(Jet a, Jet b) noexcept {
  return {a.value - b.value, a.rate - b.rate, a.accel - b.accel};
}
constexpr Jet operator-(Jet a) noexcept { return {-a.value, -a.rate, -a.accel}; }
constexpr Jet operator*(Jet a, Jet b) noexcept {
  return {a.value * b.value, a.rate * b.value + a.value * b.rate,
          a.accel * b.value + 2.0 * a.rate * b.rate + a.value * b.accel};
}
constexpr Jet operator*(double k, Jet a) noexcept { return {k * a.value, k * a.rate, k * a.accel}; }
constexpr Jet operator*(Jet a, double k) noexcept { return k * a; }
constexpr Jet operator+(Jet a, double k) noexcept { return {a.value + k, a.rate, a.accel}; }
constexpr Jet operator+(double k, Jet a) noexcept { return a + k; }

/// f(g(t)) given f, f', f'' at g(t).
constexpr Jet chain(Jet g, double f, double f1, double f2) noexcept {
  return {f, f1 * g.rate, f2 * g.rate * g.rate + f1 * g.accel};
}

inline Jet sin(Jet a) noexcept {
  const double s = std::sin(a.value), c = std::cos(a.value);
  return chain(a, s, c, -s);
}
inline Jet cos(Jet a) noexcept {
  const double s = std::sin(a.value), c = std::cos(a.value);
  return chain(a, c, -s, -c);
}
/// a^p for a > 0.
inline Jet pow(Jet a, double p) noexcept {
  const double f = std::pow(a.value, p);
  return chain(a, f, p * f / a.value, p * (p - 1.0) * f / (a.value * a.value));
}

}  // namespace hesa::sim

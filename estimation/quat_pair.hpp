// Pair-of-doubles forms of Vec3 and Quat and the few operations OrientationFilter's fast update
// needs (estimation/orientation_filter.cpp), each the same IEEE operations in the same order as
// the Eigen expression it replaces. Internal to the estimation library. rt-safe, header-only.
#pragma once

#include <cmath>

#include "common/double_pair.hpp"
#include "common/math_types.hpp"

namespace hesa::estimation::pair {

// OrientationFilter's update works on its vectors and quaternions as pairs of doubles (SSE2 / NEON
// registers), with the same operations in the same order as the Eigen expressions they replace (so
// the results are the same to the bit): Eigen keeps a quaternion in memory to broadcast its
// coefficients and copies its temporaries, which cost about a third of the update's
// instructions.
struct V3 {  // a Vec3: (x, y) and z
  DoublePair xy;
  double z;
};
struct Q4 {  // a quaternion's coefficients in Eigen's order: (x, y) and (z, w)
  DoublePair xy;
  DoublePair zw;
};
inline V3 load(const Vec3& v) noexcept { return {load_pair_unaligned(v.data()), v.z()}; }
inline Q4 load(const Quat& q) noexcept {
  return {load_pair_unaligned(q.coeffs().data()), load_pair_unaligned(q.coeffs().data() + 2)};
}
inline void store(Vec3& v, const V3& r) noexcept {
  store_pair_unaligned(v.data(), r.xy);
  v.z() = r.z;
}
inline void store(Quat& q, const Q4& r) noexcept {
  store_pair_unaligned(q.coeffs().data(), r.xy);
  store_pair_unaligned(q.coeffs().data() + 2, r.zw);
}
inline V3 operator+(const V3& a, const V3& b) noexcept { return {a.xy + b.xy, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) noexcept { return {a.xy - b.xy, a.z - b.z}; }
inline V3 operator*(double k, const V3& a) noexcept { return {k * a.xy, k * a.z}; }
inline Q4 operator*(const Q4& a, double k) noexcept { return {a.xy * k, a.zw * k}; }
inline DoublePair swapped(DoublePair v) noexcept { return __builtin_shufflevector(v, v, 1, 0); }
inline DoublePair lane0(DoublePair v) noexcept { return __builtin_shufflevector(v, v, 0, 0); }
inline DoublePair lane1(DoublePair v) noexcept { return __builtin_shufflevector(v, v, 1, 1); }
/// (−v0, v1) and (v0, −v1): a multiplication by ∓1, an exact sign flip.
inline DoublePair negate_lane0(DoublePair v) noexcept { return v * DoublePair{-1.0, 1.0}; }
inline DoublePair negate_lane1(DoublePair v) noexcept { return v * DoublePair{1.0, -1.0}; }
/// The conjugate (−x, −y, −z, w): the inverse rotation of a unit quaternion.
inline Q4 conjugate(const Q4& q) noexcept { return {-q.xy, negate_lane0(q.zw)}; }
/// Vec3::squaredNorm(): (x² + y²) + z².
inline double squared_norm(const V3& v) noexcept {
  const DoublePair p = v.xy * v.xy;
  return (p[0] + p[1]) + v.z * v.z;
}
/// Quaternion::squaredNorm(), summed as Eigen does: (x² + z²) + (y² + w²).
inline double squared_norm(const Q4& q) noexcept { return lane_sum(q.xy * q.xy + q.zw * q.zw); }
/// a ⊗ b, Eigen's SSE2 quaternion product (Geometry_SIMD.h) operation for operation.
inline Q4 product(const Q4& a, const Q4& b) noexcept {
  const DoublePair ax = lane0(a.xy), ay = lane1(a.xy), az = lane0(a.zw), aw = lane1(a.zw);
  const DoublePair t1 = aw * b.xy + ay * b.zw;
  const DoublePair t2 = az * b.xy - ax * b.zw;
  const DoublePair t3 = aw * b.zw - ay * b.xy;
  const DoublePair t4 = az * b.zw + ax * b.xy;
  return {t1 + negate_lane0(swapped(t2)), swapped(swapped(t3) + negate_lane0(t4))};
}
/// Quaternion::_transformVector (q · v · q*, q unit): uv = 2 (q_v × v), v + w·uv + q_v × uv.
inline V3 rotate(const Q4& q, const V3& v) noexcept {
  const double qx = q.xy[0], qy = q.xy[1], qz = q.zw[0], qw = q.zw[1];
  const double vx = v.xy[0], vy = v.xy[1], vz = v.z;
  double ux = qy * vz - qz * vy, uy = qz * vx - qx * vz, uz = qx * vy - qy * vx;
  ux += ux;
  uy += uy;
  uz += uz;
  return {DoublePair{(vx + qw * ux) + (qy * uz - qz * uy), (vy + qw * uy) + (qz * ux - qx * uz)},
          (vz + qw * uz) + (qx * uy - qy * ux)};
}

/// Below this |‖q‖² − 1| a quaternion is renormalised by the series instead of sqrt + division.
constexpr double kSeriesNormLimit = 1e-6;

/// The factor that scales q to unit norm, and ‖q‖ − 1 (the S24 norm error, signed). A product
/// of unit quaternions is unit up to rounding: for e = ‖q‖² − 1 below kSeriesNormLimit the series
/// 1/‖q‖ = 1 − e/2 + 3e²/8 and ‖q‖ − 1 = e/2 − e²/8 are exact to below rounding (the next terms
/// are < 0.32·|e|³ ≤ 3.2e-19) and need neither sqrt nor a division, both long-latency
/// instructions on the update's critical path. q = 0 gives factor 1 (it stays 0, norm error −1).
struct NormFactor {
  double factor;
  double norm_error;
};
inline NormFactor unit_factor(const Q4& q) noexcept {
  const double e = squared_norm(q) - 1.0;
  if (std::abs(e) < kSeriesNormLimit) return {1.0 - e * (0.5 - 0.375 * e), e * (0.5 - 0.125 * e)};
  const double n = std::sqrt(e + 1.0);
  return {n > 0.0 ? 1.0 / n : 1.0, n - 1.0};
}

}  // namespace hesa::estimation::pair

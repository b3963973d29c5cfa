// A rotation built as a product of elementary rotations whose angles are Jets, giving the
// rotation together with its angular velocity and angular acceleration, both in the world frame,
// analytically: appending R_e(θ) about the local axis e (in the frame built so far) adds
// u·θ̇ to ω and (ω × u)·θ̇ + u·θ̈ to α, with u = R·e in world axes.
#pragma once

#include "common/math_types.hpp"
#include "sim/jet.hpp"

namespace hesa::sim {

enum class Axis : int { kX = 0, kY = 1, kZ = 2 };

inline Mat3 elementary_rotation(Axis axis, double angle_rad) noexcept {
  const Vec3 e = Vec3::Unit(static_cast<int>(axis));
  return Eigen::AngleAxisd(angle_rad, e).toRotationMatrix();
}

struct RotationChain {
  Mat3 rotation = Mat3::Identity();                     ///< local → world
  Vec3 angular_velocity_world_rad_s = Vec3::Zero();     ///< ω of the local frame, world axes
  Vec3 angular_acceleration_world_rad_s2 = Vec3::Zero();

  /// Appends a rotation about the current local axis. // rt-safe
  void rotate(Axis axis, Jet angle_rad) noexcept {
    const Vec3 u = rotation.col(static_cast<int>(axis));
    angular_acceleration_world_rad_s2 +=
        angular_velocity_world_rad_s.cross(u) * angle_rad.rate + u * angle_rad.accel;
    angular_velocity_world_rad_s += u * angle_rad.rate;
    rotation = rotation * elementary_rotation(axis, angle_rad.value);
  }
  /// Appends a constant rotation (local → previous local). // rt-safe
  void rotate_constant(const Mat3& r) noexcept { rotation = rotation * r; }
};

/// World-frame position, velocity and acceleration of a point.
struct PointMotion {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_m_s = Vec3::Zero();
  Vec3 acceleration_m_s2 = Vec3::Zero();
};

/// The motion of the point fixed at `offset_in_local` on a body whose origin moves as `origin`
/// and whose orientation is `body`. // rt-safe
inline PointMotion point_on_body(const PointMotion& origin, const RotationChain& body,
                                 const Vec3& offset_in_local) noexcept {
  const Vec3 r = body.rotation * offset_in_local;
  const Vec3& w = body.angular_velocity_world_rad_s;
  const Vec3& a = body.angular_acceleration_world_rad_s2;
  PointMotion p;
  p.position_m = origin.position_m + r;
  p.velocity_m_s = origin.velocity_m_s + w.cross(r);
  p.acceleration_m_s2 = origin.acceleration_m_s2 + a.cross(r) + w.cross(w.cross(r));
  return p;
}

/// The motion of a point given by its coordinates `local` (with their derivatives, all in the
/// frame's axes) in a frame with origin motion `frame_origin` and orientation `frame`. // rt-safe
inline PointMotion point_in_moving_frame(const PointMotion& frame_origin, const RotationChain& frame,
                                         const PointMotion& local) noexcept {
  const Vec3 r = frame.rotation * local.position_m;
  const Vec3 v_rel = frame.rotation * local.velocity_m_s;
  const Vec3 a_rel = frame.rotation * local.acceleration_m_s2;
  const Vec3& w = frame.angular_velocity_world_rad_s;
  const Vec3& a = frame.angular_acceleration_world_rad_s2;
  PointMotion p;
  p.position_m = frame_origin.position_m + r;
  p.velocity_m_s = frame_origin.velocity_m_s + w.cross(r) + v_rel;
  p.acceleration_m_s2 =
      frame_origin.acceleration_m_s2 + a.cross(r) + w.cross(w.cross(r)) + 2.0 * w.cross(v_rel) + a_rel;
  return p;
}

}  // namespace hesa::sim

// Fixed-size Eigen aliases. Only these are used on the real-time path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hesa {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

}  // namespace hesa

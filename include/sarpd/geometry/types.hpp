#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sarpd::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Quat = Eigen::Quaterniond;
/// A rigid transform. Named by frames: `T_a_b` maps coordinates in b to a (p_a = T_a_b * p_b).
using Pose = Eigen::Isometry3d;

}  // namespace sarpd::geometry

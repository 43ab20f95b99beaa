#pragma once

// The forward kinematics loop shared by forwardKinematics() (any chain, dynamic Jacobian) and
// Psm::tipPose() (6 joints, fixed-size Jacobian, no allocation: IK calls it in its inner loop).

#include <cstddef>
#include <span>

#include <sarpd/kinematics/dh.hpp>

namespace sarpd::kinematics::detail {

/// Fills T_base_link[i] (frame i+1) and returns T_base_tip. With J, fills the 6xN tip Jacobian in
/// the tip's local tangent [rho; theta]: a joint turning about (or sliding along) z_i at o_i moves
/// the tip with the base-frame twist w = z_i, v = z_i x (p_tip - o_i) (prismatic: w = 0, v = z_i);
/// the local tangent is that twist in tip coordinates, R_base_tip^T (v, w).
template <typename JacobianT>
Pose chainForward(std::span<const DhJoint> joints, const Pose& T_last_tip,
                  std::span<const double> q, std::span<Pose> T_base_link, JacobianT* J) {
  Pose T = Pose::Identity();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    T = T * dhTransform(joints[i], q[i]);
    T_base_link[i] = T;
  }
  const Pose T_base_tip = T * T_last_tip;
  if (J != nullptr) {
    const Mat3 R_tip_base = T_base_tip.linear().transpose();
    const Vec3 p_tip = T_base_tip.translation();
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const Vec3 z = T_base_link[i].linear().col(2);
      const auto c = static_cast<Eigen::Index>(i);
      if (joints[i].type == JointType::kRevolute) {
        J->template block<3, 1>(0, c) = R_tip_base * z.cross(p_tip - T_base_link[i].translation());
        J->template block<3, 1>(3, c) = R_tip_base * z;
      } else {
        J->template block<3, 1>(0, c) = R_tip_base * z;
        J->template block<3, 1>(3, c).setZero();
      }
    }
  }
  return T_base_tip;
}

}  // namespace sarpd::kinematics::detail

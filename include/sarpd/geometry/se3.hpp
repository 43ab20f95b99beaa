#pragma once

// SE(3) on Eigen::Isometry3d, in manif's conventions: the tangent is tau = [rho; theta]
// (translation part first), perturbations are local: T (+) tau = T * Exp(tau).
// Every Jacobian is optional and named J_out_in; se3_test.cpp checks each against finite
// differences with sarpd::testing::checkJacobians.

#include <sarpd/geometry/types.hpp>

namespace sarpd::geometry {

[[nodiscard]] Pose se3Exp(const Vec6& tau, Mat6* J_T_tau = nullptr);
[[nodiscard]] Vec6 se3Log(const Pose& T, Mat6* J_tau_T = nullptr);

/// Right Jacobian of SE(3) and its inverse; the left ones are Jl(tau) = Jr(-tau).
[[nodiscard]] Mat6 se3RightJacobian(const Vec6& tau);
[[nodiscard]] Mat6 se3RightJacobianInverse(const Vec6& tau);
[[nodiscard]] Mat6 se3LeftJacobian(const Vec6& tau);
[[nodiscard]] Mat6 se3LeftJacobianInverse(const Vec6& tau);

/// Adjoint: Ad(T) tau = Log(T Exp(tau) T^-1) for the [rho; theta] ordering.
[[nodiscard]] Mat6 se3Adjoint(const Pose& T);

/// T_a_c = T_a_b * T_b_c.
[[nodiscard]] Pose se3Compose(const Pose& T_a_b, const Pose& T_b_c, Mat6* J_out_ab = nullptr,
                              Mat6* J_out_bc = nullptr);
/// T^-1.
[[nodiscard]] Pose se3Inverse(const Pose& T, Mat6* J_out_T = nullptr);
/// p_a = T_a_b * p_b.
[[nodiscard]] Vec3 se3Act(const Pose& T_a_b, const Vec3& p_b, Mat36* J_out_T = nullptr,
                          Mat3* J_out_p = nullptr);

/// T (+) tau = T * Exp(tau) and T1 (-) T0 = Log(T0^-1 T1).
[[nodiscard]] Pose se3Plus(const Pose& T, const Vec6& tau);
[[nodiscard]] Vec6 se3Minus(const Pose& T1, const Pose& T0);

/// Builds a pose from a translation and a rotation (any of the Eigen rotation types).
[[nodiscard]] Pose makePose(const Mat3& R, const Vec3& t);
[[nodiscard]] Pose makePose(const Quat& q, const Vec3& t);
/// A pose from a 4x4 homogeneous matrix; the rotation block is projected onto SO(3).
[[nodiscard]] Pose poseFromMatrix(const Eigen::Matrix4d& M);

/// Distance between two poses: translation (same unit as the poses) and rotation angle (rad).
struct PoseDistance {
  double translation = 0.0;
  double rotation = 0.0;
};
[[nodiscard]] PoseDistance poseDistance(const Pose& A, const Pose& B);

}  // namespace sarpd::geometry

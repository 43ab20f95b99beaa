#pragma once

// SO(3) on Eigen matrices, in manif's conventions: the tangent is a rotation vector theta,
// perturbations are local ("right"): R (+) theta = R * Exp(theta). Every Jacobian is optional and
// named J_out_in; each is checked against finite differences in so3_test.cpp.

#include <sarpd/geometry/types.hpp>

namespace sarpd::geometry {

/// Skew-symmetric matrix: hat(a) * b = a x b.
[[nodiscard]] Mat3 hat(const Vec3& v);
/// Inverse of hat for a skew-symmetric matrix (the antisymmetric part of any matrix).
[[nodiscard]] Vec3 vee(const Mat3& m);

/// Exp: rotation vector -> rotation matrix (Rodrigues), exact near theta = 0.
/// J_R_theta is the right Jacobian Jr(theta).
[[nodiscard]] Mat3 so3Exp(const Vec3& theta, Mat3* J_R_theta = nullptr);
/// Log: rotation matrix -> rotation vector with |theta| <= pi, stable near 0 and near pi.
/// J_theta_R is the inverse right Jacobian Jr^-1(theta).
[[nodiscard]] Vec3 so3Log(const Mat3& R, Mat3* J_theta_R = nullptr);

/// Right Jacobian Jr(theta) and its inverse; the left ones are Jl(theta) = Jr(-theta).
[[nodiscard]] Mat3 so3RightJacobian(const Vec3& theta);
[[nodiscard]] Mat3 so3RightJacobianInverse(const Vec3& theta);
[[nodiscard]] Mat3 so3LeftJacobian(const Vec3& theta);
[[nodiscard]] Mat3 so3LeftJacobianInverse(const Vec3& theta);

/// R_a_c = R_a_b * R_b_c.
[[nodiscard]] Mat3 so3Compose(const Mat3& R_a_b, const Mat3& R_b_c, Mat3* J_out_ab = nullptr,
                              Mat3* J_out_bc = nullptr);
/// R^T.
[[nodiscard]] Mat3 so3Inverse(const Mat3& R, Mat3* J_out_R = nullptr);
/// R * v.
[[nodiscard]] Vec3 so3Act(const Mat3& R, const Vec3& v, Mat3* J_out_R = nullptr,
                          Mat3* J_out_v = nullptr);

/// R (+) theta = R * Exp(theta) and R1 (-) R0 = Log(R0^T R1).
[[nodiscard]] Mat3 so3Plus(const Mat3& R, const Vec3& theta);
[[nodiscard]] Vec3 so3Minus(const Mat3& R1, const Mat3& R0);

/// Nearest rotation matrix (SVD projection), for matrices read from files or accumulated drift.
[[nodiscard]] Mat3 so3Orthonormalize(const Mat3& M);
/// True when M is a rotation to within `tol` (M^T M = I and det M = +1).
[[nodiscard]] bool isRotation(const Mat3& M, double tol = 1e-6);

}  // namespace sarpd::geometry

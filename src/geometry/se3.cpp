#include <cmath>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::geometry {
namespace {

// Q(rho, theta): the off-diagonal block of the SE(3) left Jacobian (Barfoot, "State Estimation
// for Robotics", eq. 7.86; manif's fillQ). Series below 0.1 rad avoid the cancellation in the
// closed-form coefficients.
Mat3 fillQ(const Vec3& rho, const Vec3& theta) {
  const double t2 = theta.squaredNorm();
  double c1 = 0.0;  // (t - sin t) / t^3
  double c2 = 0.0;  // (1 - t^2/2 - cos t) / t^4
  double c3 = 0.0;  // c2 - 3 (t - sin t - t^3/6) / t^5
  if (t2 < 0.01) {
    c1 = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    c2 = -1.0 / 24.0 + t2 / 720.0 - t2 * t2 / 40320.0;
    c3 = c2 - 3.0 * (-1.0 / 120.0 + t2 / 5040.0 - t2 * t2 / 362880.0);
  } else {
    const double t = std::sqrt(t2);
    const double s = std::sin(t);
    const double c = std::cos(t);
    c1 = (t - s) / (t2 * t);
    c2 = (1.0 - t2 / 2.0 - c) / (t2 * t2);
    c3 = c2 - 3.0 * (t - s - t2 * t / 6.0) / (t2 * t2 * t);
  }
  const Mat3 V = hat(rho);
  const Mat3 W = hat(theta);
  const Mat3 WV = W * V;
  const Mat3 VW = V * W;
  const Mat3 WVW = WV * W;
  return 0.5 * V + c1 * (WV + VW + WVW) - c2 * (W * WV + VW * W - 3.0 * WVW) -
         0.5 * c3 * (WVW * W + W * WVW);
}

Vec3 rhoOf(const Vec6& tau) {
  return tau.head<3>();
}
Vec3 thetaOf(const Vec6& tau) {
  return tau.tail<3>();
}

}  // namespace

Mat6 se3LeftJacobian(const Vec6& tau) {
  Mat6 J = Mat6::Zero();
  const Mat3 Jl = so3LeftJacobian(thetaOf(tau));
  J.topLeftCorner<3, 3>() = Jl;
  J.bottomRightCorner<3, 3>() = Jl;
  J.topRightCorner<3, 3>() = fillQ(rhoOf(tau), thetaOf(tau));
  return J;
}

Mat6 se3RightJacobian(const Vec6& tau) {
  return se3LeftJacobian(-tau);
}

Mat6 se3LeftJacobianInverse(const Vec6& tau) {
  Mat6 J = Mat6::Zero();
  const Mat3 Jl_inv = so3LeftJacobianInverse(thetaOf(tau));
  J.topLeftCorner<3, 3>() = Jl_inv;
  J.bottomRightCorner<3, 3>() = Jl_inv;
  J.topRightCorner<3, 3>() = -Jl_inv * fillQ(rhoOf(tau), thetaOf(tau)) * Jl_inv;
  return J;
}

Mat6 se3RightJacobianInverse(const Vec6& tau) {
  return se3LeftJacobianInverse(-tau);
}

Pose se3Exp(const Vec6& tau, Mat6* J_T_tau) {
  if (J_T_tau != nullptr) *J_T_tau = se3RightJacobian(tau);
  Pose T = Pose::Identity();
  T.linear() = so3Exp(thetaOf(tau));
  T.translation() = so3LeftJacobian(thetaOf(tau)) * rhoOf(tau);
  return T;
}

Vec6 se3Log(const Pose& T, Mat6* J_tau_T) {
  const Vec3 theta = so3Log(T.linear());
  Vec6 tau;
  tau << so3LeftJacobianInverse(theta) * T.translation(), theta;
  if (J_tau_T != nullptr) *J_tau_T = se3RightJacobianInverse(tau);
  return tau;
}

Mat6 se3Adjoint(const Pose& T) {
  Mat6 Ad = Mat6::Zero();
  const Mat3& R = T.linear();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.bottomRightCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = hat(T.translation()) * R;
  return Ad;
}

Pose se3Compose(const Pose& T_a_b, const Pose& T_b_c, Mat6* J_out_ab, Mat6* J_out_bc) {
  if (J_out_ab != nullptr) *J_out_ab = se3Adjoint(T_b_c.inverse(Eigen::Isometry));
  if (J_out_bc != nullptr) *J_out_bc = Mat6::Identity();
  return T_a_b * T_b_c;
}

Pose se3Inverse(const Pose& T, Mat6* J_out_T) {
  if (J_out_T != nullptr) *J_out_T = -se3Adjoint(T);
  return T.inverse(Eigen::Isometry);
}

Vec3 se3Act(const Pose& T_a_b, const Vec3& p_b, Mat36* J_out_T, Mat3* J_out_p) {
  const Mat3& R = T_a_b.linear();
  if (J_out_T != nullptr) {
    J_out_T->leftCols<3>() = R;
    J_out_T->rightCols<3>() = -R * hat(p_b);
  }
  if (J_out_p != nullptr) *J_out_p = R;
  return T_a_b * p_b;
}

Pose se3Plus(const Pose& T, const Vec6& tau) {
  return T * se3Exp(tau);
}

Vec6 se3Minus(const Pose& T1, const Pose& T0) {
  return se3Log(T0.inverse(Eigen::Isometry) * T1);
}

Pose makePose(const Mat3& R, const Vec3& t) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Pose makePose(const Quat& q, const Vec3& t) {
  return makePose(q.normalized().toRotationMatrix(), t);
}

Pose poseFromMatrix(const Eigen::Matrix4d& M) {
  return makePose(so3Orthonormalize(M.topLeftCorner<3, 3>()), M.topRightCorner<3, 1>());
}

PoseDistance poseDistance(const Pose& A, const Pose& B) {
  return {(A.translation() - B.translation()).norm(),
          so3Log(A.linear().transpose() * B.linear()).norm()};
}

}  // namespace sarpd::geometry

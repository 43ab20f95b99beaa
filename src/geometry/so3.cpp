#include <cmath>

#include <Eigen/SVD>

#include <sarpd/geometry/so3.hpp>

namespace sarpd::geometry {
namespace {

// Below this angle the closed forms lose precision to cancellation; Taylor series take over.
constexpr double kSmallAngle = 1e-5;

}  // namespace

Mat3 hat(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

Vec3 vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Mat3 so3RightJacobian(const Vec3& theta) {
  const double t2 = theta.squaredNorm();
  const Mat3 W = hat(theta);
  if (t2 < kSmallAngle * kSmallAngle) return Mat3::Identity() - 0.5 * W + W * W / 6.0;
  const double t = std::sqrt(t2);
  return Mat3::Identity() - (1.0 - std::cos(t)) / t2 * W + (t - std::sin(t)) / (t2 * t) * W * W;
}

Mat3 so3RightJacobianInverse(const Vec3& theta) {
  const double t2 = theta.squaredNorm();
  const Mat3 W = hat(theta);
  if (t2 < kSmallAngle * kSmallAngle) return Mat3::Identity() + 0.5 * W + W * W / 12.0;
  const double t = std::sqrt(t2);
  return Mat3::Identity() + 0.5 * W +
         (1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t))) * W * W;
}

Mat3 so3LeftJacobian(const Vec3& theta) {
  return so3RightJacobian(-theta);
}
Mat3 so3LeftJacobianInverse(const Vec3& theta) {
  return so3RightJacobianInverse(-theta);
}

Mat3 so3Exp(const Vec3& theta, Mat3* J_R_theta) {
  if (J_R_theta != nullptr) *J_R_theta = so3RightJacobian(theta);
  const double t2 = theta.squaredNorm();
  const Mat3 W = hat(theta);
  if (t2 < kSmallAngle * kSmallAngle) return Mat3::Identity() + W + 0.5 * W * W;
  const double t = std::sqrt(t2);
  return Mat3::Identity() + std::sin(t) / t * W + (1.0 - std::cos(t)) / t2 * W * W;
}

Vec3 so3Log(const Mat3& R, Mat3* J_theta_R) {
  // Through the quaternion: Eigen's matrix -> quaternion conversion is stable everywhere, and
  // atan2 keeps the angle accurate both near 0 and near pi (where acos((tr - 1) / 2) is not).
  Quat q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double n = v.norm();
  Vec3 theta;
  if (n < 1e-12) {
    theta = (2.0 / q.w()) * v;  // angle = 2 n / w to third order
  } else {
    theta = (2.0 * std::atan2(n, q.w()) / n) * v;
  }
  if (J_theta_R != nullptr) *J_theta_R = so3RightJacobianInverse(theta);
  return theta;
}

Mat3 so3Compose(const Mat3& R_a_b, const Mat3& R_b_c, Mat3* J_out_ab, Mat3* J_out_bc) {
  if (J_out_ab != nullptr) *J_out_ab = R_b_c.transpose();
  if (J_out_bc != nullptr) *J_out_bc = Mat3::Identity();
  return R_a_b * R_b_c;
}

Mat3 so3Inverse(const Mat3& R, Mat3* J_out_R) {
  if (J_out_R != nullptr) *J_out_R = -R;
  return R.transpose();
}

Vec3 so3Act(const Mat3& R, const Vec3& v, Mat3* J_out_R, Mat3* J_out_v) {
  if (J_out_R != nullptr) *J_out_R = -R * hat(v);
  if (J_out_v != nullptr) *J_out_v = R;
  return R * v;
}

Mat3 so3Plus(const Mat3& R, const Vec3& theta) {
  return R * so3Exp(theta);
}

Vec3 so3Minus(const Mat3& R1, const Mat3& R0) {
  return so3Log(R0.transpose() * R1);
}

Mat3 so3Orthonormalize(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

bool isRotation(const Mat3& M, double tol) {
  if (!M.allFinite()) return false;
  return (M.transpose() * M - Mat3::Identity()).cwiseAbs().maxCoeff() <= tol &&
         std::abs(M.determinant() - 1.0) <= tol;
}

}  // namespace sarpd::geometry

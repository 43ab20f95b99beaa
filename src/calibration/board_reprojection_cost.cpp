// Eq. 9 as a Ceres cost (board_reprojection_cost.hpp).

#include "board_reprojection_cost.hpp"

#include <Eigen/Core>

#include <sarpd/geometry/so3.hpp>

namespace sarpd::calibration::detail {

using geometry::Mat3;
using geometry::Vec3;

geometry::Pose perturbed(const geometry::Pose& T0, const double* x) {
  const Eigen::Map<const Vec3> rho(x);
  const Eigen::Map<const Vec3> theta(x + 3);
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = geometry::so3Exp(theta) * T0.linear();
  T.translation() = T0.translation() + rho;
  return T;
}

BoardReprojectionCost::BoardReprojectionCost(const camera::CameraModel& camera,
                                             const geometry::Pose& T0_cam_base,
                                             const geometry::Pose& T_base_link,
                                             const geometry::Pose& T0_link_board,
                                             const geometry::Vec3& corner_squares,
                                             const geometry::Vec2& corner_px,
                                             const geometry::Pose& T_eye_cam)
    : camera_(camera),
      T0_cam_base_(T0_cam_base),
      T_base_link_(T_base_link),
      T0_link_board_(T0_link_board),
      corner_(corner_squares),
      z_(corner_px),
      T_eye_cam_(T_eye_cam) {}

bool BoardReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const geometry::Pose T_cam_base = perturbed(T0_cam_base_, parameters[0]);
  const geometry::Pose T_link_board = perturbed(T0_link_board_, parameters[1]);
  const double s = parameters[2][0];
  const Vec3 p_board = s * corner_;
  const Vec3 p_link = T_link_board * p_board;
  const Vec3 p_base = T_base_link_ * p_link;
  const Vec3 p_cam = T_cam_base * p_base;
  geometry::Mat23 J_uv_eye;
  const std::optional<geometry::Vec2> uv = camera::project(camera_, T_eye_cam_ * p_cam, &J_uv_eye);
  if (!uv) return false;  // behind the camera: Ceres rejects the step
  const geometry::Mat23 J_uv_p = J_uv_eye * T_eye_cam_.linear();
  residuals[0] = uv->x() - z_.x();
  residuals[1] = uv->y() - z_.y();
  if (jacobians == nullptr) return true;

  // d(Exp(theta) R0 p)/dtheta = -hat(Exp(theta) R0 p) Jl(theta).
  const geometry::Mat23 J_uv_base = J_uv_p * T_cam_base.linear();
  const geometry::Mat23 J_uv_link = J_uv_base * T_base_link_.linear();
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(jacobians[0]);
    const Eigen::Map<const Vec3> theta(parameters[0] + 3);
    J.leftCols<3>() = J_uv_p;
    J.rightCols<3>() =
        -J_uv_p * geometry::hat(T_cam_base.linear() * p_base) * geometry::so3LeftJacobian(theta);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(jacobians[1]);
    const Eigen::Map<const Vec3> theta(parameters[1] + 3);
    J.leftCols<3>() = J_uv_link;
    J.rightCols<3>() = -J_uv_link * geometry::hat(T_link_board.linear() * p_board) *
                       geometry::so3LeftJacobian(theta);
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 1>> J(jacobians[2]);
    J = J_uv_link * T_link_board.linear() * corner_;
  }
  return true;
}

}  // namespace sarpd::calibration::detail

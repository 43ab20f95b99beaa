#pragma once

// Eq. 9 for one corner of one image as a Ceres cost with analytic Jacobians (internal to the
// calibration; its test checks them against Ceres's numeric differentiation).
//
// Parameters, each a perturbation of a fixed reference pose (so the blocks stay plain vectors,
// and the Jacobians exact at any value):
//   hand_eye[6] = (rho, theta):  T_cam_base   = (Exp(theta) R0_cam_base,   t0_cam_base + rho)
//   mount[6]    = (rho, theta):  T_link_board = (Exp(theta) R0_link_board, t0_link_board + rho)
//   square[1]   = s
// Residual: project(T_eye_cam * T_cam_base * T_base_link * T_link_board * (s * c)) - z, pixels,
// where T_eye_cam is the identity for the left camera (the hand-eye's) and the rig's
// T_right_left for the right one.

#include <ceres/ceres.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::calibration::detail {

/// T = (Exp(theta) R0, t0 + rho) for x = (rho, theta).
[[nodiscard]] geometry::Pose perturbed(const geometry::Pose& T0, const double* x);

class BoardReprojectionCost final : public ceres::SizedCostFunction<2, 6, 6, 1> {
 public:
  /// corner_squares: the corner in the board frame in units of squares (c, r, 0); corner_px:
  /// where it was found. The camera must outlive the cost.
  BoardReprojectionCost(const camera::CameraModel& camera, const geometry::Pose& T0_cam_base,
                        const geometry::Pose& T_base_link, const geometry::Pose& T0_link_board,
                        const geometry::Vec3& corner_squares, const geometry::Vec2& corner_px,
                        const geometry::Pose& T_eye_cam = geometry::Pose::Identity());

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const camera::CameraModel& camera_;
  geometry::Pose T0_cam_base_;
  geometry::Pose T_base_link_;
  geometry::Pose T0_link_board_;
  geometry::Vec3 corner_;
  geometry::Vec2 z_;
  geometry::Pose T_eye_cam_;
};

}  // namespace sarpd::calibration::detail

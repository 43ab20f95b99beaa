#pragma once

// A synthetic hand-eye capture for the calibration tests (test-only): the recorded da Vinci
// rig's left camera, a Classic PSM with its large needle driver, a board on the shaft, poses
// from planCapturePoses, and corners projected through the true hand-eye, mounting and square
// size with Gaussian noise.

#include <random>
#include <vector>

#include <sarpd/calibration/capture_planner.hpp>
#include <sarpd/calibration/hand_eye_calibration.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>

namespace sarpd::calibration::testing {

struct SyntheticCapture {
  camera::StereoRig rig;
  camera::CameraModel camera;  ///< rig.left
  kinematics::Psm psm;
  BoardMount design;
  geometry::Pose T_cam_base_true = geometry::Pose::Identity();
  geometry::Pose T_link_board_true = geometry::Pose::Identity();
  double square_true = 0.0;
  std::vector<kinematics::PsmJoints> joints;
  std::vector<CaptureObservation> observations;
};

inline camera::StereoRig daVinciRig() {
  return camera::readOpenCvStereoCalibration(sarpd::davinciCalibrationFile(), 1e-3);
}

/// noise_px: the RMS of each corner's 2D displacement (each axis noise_px / sqrt 2).
inline SyntheticCapture syntheticCapture(int images, double noise_px, std::uint64_t seed) {
  const camera::StereoRig rig = daVinciRig();
  SyntheticCapture s{
      rig,
      rig.left,
      kinematics::Psm(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")),
      shaftBoardMount({8, 5, 0.003}),
      {},
      {},
      0.0,
      {},
      {}};
  // The peg transfer's right arm: base 90 mm right of and 50 mm behind the lens.
  geometry::Pose T_cam_base_design = geometry::Pose::Identity();
  T_cam_base_design.linear() << 0.8715755371245493, 0.0, 0.4902612396325589, 0.0, -1.0, 0.0,
      0.4902612396325589, 0.0, -0.8715755371245493;
  T_cam_base_design.translation() = geometry::Vec3(0.09, 0.0, -0.05);
  geometry::Vec6 error;
  error << 0.006, -0.004, 0.003, 0.03, -0.02, 0.04;
  s.T_cam_base_true = geometry::se3Exp(error) * T_cam_base_design;
  geometry::Vec6 mount_error;
  mount_error << 0.0015, -0.001, 0.0008, 0.02, -0.025, 0.015;
  s.T_link_board_true = s.design.T_link_board * geometry::se3Exp(mount_error);
  s.square_true = 1.007 * s.design.board.square_m;
  CapturePlanOptions plan;
  plan.count = images;
  plan.seed = seed;
  BoardMount true_mount = s.design;
  true_mount.T_link_board = s.T_link_board_true;
  true_mount.board.square_m = s.square_true;
  s.joints = planCapturePoses(s.psm, s.camera, s.T_cam_base_true, true_mount, plan);
  std::mt19937_64 rng(seed + 17);
  std::normal_distribution<double> noise(0.0, noise_px / std::sqrt(2.0));
  const std::vector<geometry::Vec3> corners = boardCorners(s.design.board, s.square_true);
  for (const kinematics::PsmJoints& q : s.joints) {
    CaptureObservation o;
    o.T_base_link = s.psm.fk(q).link(s.design.link);
    const geometry::Pose T_cam_board = s.T_cam_base_true * o.T_base_link * s.T_link_board_true;
    std::vector<geometry::Vec2> px;
    for (const geometry::Vec3& c : corners)
      px.push_back(*camera::project(s.camera, T_cam_board * c) +
                   geometry::Vec2(noise(rng), noise(rng)));
    o.corners_px = px;
    // The right image's, where it sees the whole board.
    std::vector<geometry::Vec2> right;
    for (const geometry::Vec3& c : corners) {
      const auto uv = camera::project(s.rig.right, s.rig.T_right_left * T_cam_board * c);
      if (!uv || uv->x() < 0 || uv->y() < 0 || uv->x() > s.rig.right.width - 1 ||
          uv->y() > s.rig.right.height - 1)
        break;
      right.push_back(*uv + geometry::Vec2(noise(rng), noise(rng)));
    }
    if (right.size() == corners.size()) o.right_corners_px = right;
    s.observations.push_back(o);
  }
  return s;
}

inline double translationError(const geometry::Pose& a, const geometry::Pose& b) {
  return (a.translation() - b.translation()).norm();
}
inline double rotationErrorDeg(const geometry::Pose& a, const geometry::Pose& b) {
  return geometry::so3Minus(a.linear(), b.linear()).norm() * 180.0 / M_PI;
}

}  // namespace sarpd::calibration::testing

#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Core>  // before opencv2/core/eigen.hpp, which needs it
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <sarpd/camera/camera_info.hpp>
#include <sarpd/common/error.hpp>

#include "calibration_checks.hpp"
#include "stereo_rectification.hpp"

namespace sarpd::camera {

namespace {

CameraModel modelFromInfo(const CameraInfo& info, const detail::ErrorAt& error_at) {
  if (info.image_width <= 0)
    throw error_at("image_width", fmt::format("must be positive, got {}", info.image_width));
  if (info.image_height <= 0)
    throw error_at("image_height", fmt::format("must be positive, got {}", info.image_height));
  CameraModel camera;
  camera.width = info.image_width;
  camera.height = info.image_height;
  camera.K = detail::intrinsicsFromMatrix(info.camera_matrix, "camera_matrix", error_at);
  camera.D = detail::distortionFromCoefficients(info.distortion_model, info.distortion_coefficients,
                                                "distortion_coefficients", error_at);
  camera.validate();
  return camera;
}

// The rectified-frame offset of a projection P = K_rect [I | t] (K_rect without skew).
Vec3 rectifiedOffset(const Mat34& P, const detail::ErrorAt& error_at) {
  detail::requireFinite(P, "projection_matrix", error_at);
  if (!(P(0, 0) > 0.0) || !(P(1, 1) > 0.0) || P(2, 2) != 1.0)
    throw error_at("projection_matrix",
                   fmt::format("expected [fx' 0 cx' Tx; 0 fy' cy' Ty; 0 0 1 Tz] with fx', fy' > 0, "
                               "got fx' = {}, fy' = {}, P[2][2] = {}",
                               P(0, 0), P(1, 1), P(2, 2)));
  const double tz = P(2, 3);
  return {(P(0, 3) - P(0, 2) * tz) / P(0, 0), (P(1, 3) - P(1, 2) * tz) / P(1, 1), tz};
}

}  // namespace

CameraModel cameraModelFromInfo(const CameraInfo& info) {
  return modelFromInfo(info, detail::errorInOptions("CameraInfo"));
}

CameraInfo cameraInfoFromModel(const CameraModel& camera, std::string name) {
  camera.validate();
  CameraInfo info;
  info.image_width = camera.width;
  info.image_height = camera.height;
  info.camera_name = std::move(name);
  info.camera_matrix = camera.K.matrix();
  info.distortion_model =
      camera.D.model == DistortionModel::kNone ? DistortionModel::kPlumbBob : camera.D.model;
  info.distortion_coefficients = detail::coefficientsToWrite(camera.D);
  info.rectification_matrix.setIdentity();
  info.projection_matrix.setZero();
  info.projection_matrix.leftCols<3>() = info.camera_matrix;
  return info;
}

StereoRig stereoRigFromCameraInfos(const CameraInfo& left, const CameraInfo& right) {
  const detail::ErrorAt left_error = detail::errorInOptions("CameraInfo[left]");
  const detail::ErrorAt right_error = detail::errorInOptions("CameraInfo[right]");
  StereoRig rig;
  rig.left = modelFromInfo(left, left_error);
  rig.right = modelFromInfo(right, right_error);
  const Eigen::Matrix3d R_rect_left =
      detail::rotationFromMatrix(left.rectification_matrix, "rectification_matrix", left_error);
  const Eigen::Matrix3d R_rect_right =
      detail::rotationFromMatrix(right.rectification_matrix, "rectification_matrix", right_error);
  const Vec3 t_rect = rectifiedOffset(right.projection_matrix, right_error) -
                      rectifiedOffset(left.projection_matrix, left_error);
  if (!(t_rect.norm() > 0.0))
    throw right_error("projection_matrix",
                      "its fourth column gives no baseline relative to the left camera (P[0][3] = "
                      "0: is this a mono camera_info?)");
  // p_rect_right = p_rect_left + t_rect, p_rect = R * p_cam for each camera.
  rig.T_right_left.linear() = R_rect_right.transpose() * R_rect_left;
  rig.T_right_left.translation() = R_rect_right.transpose() * t_rect;
  rig.validate();
  return rig;
}

std::pair<CameraInfo, CameraInfo> cameraInfosFromStereoRig(const StereoRig& rig,
                                                           std::string left_name,
                                                           std::string right_name) {
  rig.validate();
  rig.requireSameImageSize("stereo rectification");
  // alpha = 0: the rectified images contain valid pixels only (camera_calibration's default).
  const detail::StereoRectification r =
      detail::rectifyStereo(rig, 0.0, cv::Size(rig.left.width, rig.left.height));

  std::pair<CameraInfo, CameraInfo> infos{cameraInfoFromModel(rig.left, std::move(left_name)),
                                          cameraInfoFromModel(rig.right, std::move(right_name))};
  const auto fill = [](CameraInfo& info, const cv::Mat& R_rect, const cv::Mat& P_rect) {
    Eigen::Matrix3d Re;
    Mat34 Pe;
    cv::cv2eigen(R_rect, Re);
    cv::cv2eigen(P_rect, Pe);
    info.rectification_matrix = Re;
    info.projection_matrix = Pe;
  };
  fill(infos.first, r.R1, r.P1);
  fill(infos.second, r.R2, r.P2);
  return infos;
}

}  // namespace sarpd::camera

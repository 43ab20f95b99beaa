#pragma once

// ROS sensor_msgs/CameraInfo as a value type (the content of camera_calibration's
// left.yaml / right.yaml), and its conversions to and from sarpd's camera models.
//
// ROS semantics: R rotates the camera frame into the rectified frame (p_rect = R * p_cam) and
// P = K_rect [I | t] projects rectified points; for the right camera of a horizontal rig
// P[0][3] = fx_rect * Tx with Tx = -baseline.

#include <string>
#include <utility>

#include <Eigen/Core>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::camera {

using Mat34 = Eigen::Matrix<double, 3, 4>;

struct CameraInfo {
  int image_width = 0;
  int image_height = 0;
  std::string camera_name;
  Eigen::Matrix3d camera_matrix = Eigen::Matrix3d::Identity();  ///< K
  DistortionModel distortion_model = DistortionModel::kNone;
  Eigen::VectorXd distortion_coefficients;                             ///< D, as in the file
  Eigen::Matrix3d rectification_matrix = Eigen::Matrix3d::Identity();  ///< R
  Mat34 projection_matrix = Mat34::Zero();                             ///< P
};

/// Size, K and D of a camera_info. D may have fewer coefficients than the model uses (plumb_bob
/// with 4: k3 = 0); all of D must be zero for kNone. Throws sarpd::Error ("CameraInfo.<field>:")
/// for a skewed or malformed K, a coefficient count the model cannot take, or an invalid model.
[[nodiscard]] CameraModel cameraModelFromInfo(const CameraInfo& info);

/// A mono camera_info: R = I, P = [K | 0]; D with the model's 5 or 8 coefficients (kNone is
/// written as plumb_bob with 5 zeros, which every ROS consumer understands).
[[nodiscard]] CameraInfo cameraInfoFromModel(const CameraModel& camera, std::string name);

/// The rig described by a rectified stereo pair of camera_infos. With p_rect = R * p_cam for each
/// camera, and the right projection P_r = K_rect [I | t_rect] (its fourth column gives
/// t_rect = ((P03 - cx P23) / fx, (P13 - cy P23) / fy, P23), metres; ROS always has P23 = 0):
///   T_right_left = Rot(R_right)^T * Trans(t_rect - t_rect_left) * Rot(R_left),
/// where t_rect_left (from the left P, normally 0) allows a left P with an offset too.
/// Throws sarpd::Error for non-rotation R, a P without focal lengths, or no baseline.
[[nodiscard]] StereoRig stereoRigFromCameraInfos(const CameraInfo& left, const CameraInfo& right);

/// The rectified pair ROS camera_calibration would write for this rig: R and P from
/// cv::stereoRectify with CALIB_ZERO_DISPARITY and alpha = 0 (camera_calibration's default: the
/// rectified images show valid pixels only), rectified size = the image size.
/// stereoRigFromCameraInfos inverts it exactly (up to rounding). Both cameras must have the same
/// image size (cv::stereoRectify takes one); throws sarpd::Error otherwise.
[[nodiscard]] std::pair<CameraInfo, CameraInfo> cameraInfosFromStereoRig(const StereoRig& rig,
                                                                         std::string left_name,
                                                                         std::string right_name);

}  // namespace sarpd::camera

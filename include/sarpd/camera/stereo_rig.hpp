#pragma once

// A calibrated stereo endoscope: two cameras and the pose of the left camera in the right one.
// A mono camera is just a CameraModel.

#include <string_view>

#include <sarpd/camera/camera_model.hpp>

namespace sarpd::camera {

struct StereoRig {
  CameraModel left;
  CameraModel right;
  /// p_right = T_right_left * p_left, translation in metres (OpenCV's stereoCalibrate R, T).
  Pose T_right_left = Pose::Identity();

  /// Both cameras valid ("StereoRig.left.K.fx: ..."), T_right_left a finite rigid transform
  /// with a non-zero baseline.
  void validate() const;
  /// Throws sarpd::Error ("StereoRig.right.width: ...") unless both images have one size;
  /// `needed_for` says why, e.g. "stereo rectification".
  void requireSameImageSize(std::string_view needed_for) const;
  /// Both cameras resampled to width x height (camera_model.hpp's resampled), same baseline.
  [[nodiscard]] StereoRig resampled(int width, int height) const;
  /// Distance between the two optical centres, metres.
  [[nodiscard]] double baseline() const { return T_right_left.translation().norm(); }

  friend bool operator==(const StereoRig& a, const StereoRig& b) {
    return a.left == b.left && a.right == b.right &&
           a.T_right_left.matrix() == b.T_right_left.matrix();
  }
};

}  // namespace sarpd::camera

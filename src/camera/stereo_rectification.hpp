#pragma once

// A calibrated rig's rectification by cv::stereoRectify, as OpenCV matrices (internal to the
// camera module): the ROS camera_info files (camera_info.cpp) and the depth from the pair
// (stereo_depth.cpp) share it.

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::camera::detail {

struct StereoRectification {
  cv::Mat K1, D1, K2, D2;  ///< the cameras' intrinsics and distortion (OpenCV's order)
  cv::Mat R1, R2, P1, P2;  ///< each camera's rectifying rotation and rectified projection
  cv::Mat Q;               ///< disparity to depth
};

/// cv::stereoRectify of `rig` with CALIB_ZERO_DISPARITY, `alpha` (0: valid pixels only, 1: every
/// pixel kept) onto a canvas of `rectified_size`.
[[nodiscard]] StereoRectification rectifyStereo(const StereoRig& rig, double alpha,
                                                const cv::Size& rectified_size);

}  // namespace sarpd::camera::detail

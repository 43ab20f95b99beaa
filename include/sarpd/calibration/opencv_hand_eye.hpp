#pragma once

// The same data through OpenCV's cv::calibrateHandEye (Tsai, Park, Horaud, Andreff,
// Daniilidis), for the comparison table of `sarpd calibrate handeye` (docs/architecture.md: dVRK's
// own registration uses Horaud's method).
//
// With the camera fixed and the board on the tool (eye-to-hand), AX = XB is solved with the
// link's inverse FK as OpenCV's "gripper to base" motions and PnP's board poses as "target to
// camera": the "camera to gripper" it returns is then T_base_cam. These methods take PnP's board
// poses as they are, so a misprinted square size scales their translations; they do not model
// the mounting (it is found after, as the mean board-in-link pose) nor the corners' pixels.

#include <string>
#include <vector>

#include <sarpd/calibration/hand_eye_calibration.hpp>

namespace sarpd::calibration {

struct OpenCvHandEyeRow {
  std::string method;  ///< "Tsai", "Park", "Horaud", "Andreff", "Daniilidis"
  bool ok = false;     ///< false where OpenCV threw or gave non-finite numbers
  std::string problem;
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  geometry::Pose T_link_board = geometry::Pose::Identity();
  double rms_px = 0.0;  ///< corners of the used images under it (design square size)
};

/// One row per method, on the images `result` used (their PnP poses and readings).
[[nodiscard]] std::vector<OpenCvHandEyeRow> openCvHandEye(
    const camera::CameraModel& camera, const BoardMount& design,
    std::span<const CaptureObservation> captures, const HandEyeCalibrationResult& result);

}  // namespace sarpd::calibration

#pragma once

// The tracker's figures against the simulator's truth (docs/metrics.md, tracking): the tool tip
// from the corrected kinematics (the tracked hand-eye and the measured joints) against the true
// tip, the same with the calibrated hand-eye (kinematics only), the keypoints' reprojection error
// and the hand-eye error. Shared by `sarpd demo` (the console's tracker) and `sarpd track`
// (offline).

#include <optional>
#include <span>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/sim/metrics.hpp>

namespace sarpd::sim {

using geometry::Pose;
using geometry::Vec3;

struct TrackingTruth {
  /// The true joints' FK through the robot's true kinematics (wrist offsets, the realistic
  /// world's kinematic errors included).
  kinematics::PsmFk fk_true;
  Pose T_cam_base_true;
  /// The camera that took the image, when it is not the one the overlay is drawn with (the
  /// realistic world's lens errors); nullopt: the same.
  std::optional<camera::CameraModel> camera_true;
};

/// Fills tracking_tip_error, kinematics_only_tip_error, reprojection_error (mean over
/// `keypoints` of the overlay's pixel, through `camera`, the console's, against the image's,
/// through the true camera) and the hand-eye errors of `out` for a tool whose measured joints give
/// fk_measured, drawn with T_cam_base_tracked; the calibration gives the kinematics-only tip.
void evaluateTracking(const camera::CameraModel& camera, const kinematics::PsmFk& fk_measured,
                      const Pose& T_cam_base_tracked, const Pose& T_cam_base_calibrated,
                      const TrackingTruth& truth,
                      std::span<const kinematics::ToolKeypoint> keypoints, ToolFrameMetrics& out);

}  // namespace sarpd::sim

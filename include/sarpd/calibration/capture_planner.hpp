#pragma once

// Joint poses at which the board on the tool is seen whole, for a hand-eye capture: what the
// simulator's calibration scenario moves the arm through, and what a lab can move a real arm
// through once it knows its hand-eye roughly (as dVRK's camera registration does with its
// own exploration).

#include <cstdint>
#include <vector>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/camera/camera_model.hpp>
#include <sarpd/kinematics/psm.hpp>

namespace sarpd::calibration {

struct CapturePlanOptions {
  int count = 20;
  /// The joints are drawn uniformly within centre +- span (the roll +-60 degrees, as dVRK's
  /// registration turns it: OpenCV's Tsai, Horaud and Daniilidis fail on half turns), then kept
  /// when the board is seen as below.
  kinematics::PsmJoints centre{0.0, 0.0, 0.15, 0.0, 0.0, 0.0};
  kinematics::PsmJoints span{0.7, 0.6, 0.07, 1.05, 0.6, 0.6};
  /// Every corner at least margin_px inside the image; the board's centre within these depths
  /// (m); its normal at most max_tilt_rad off the line of sight; its squares at least
  /// min_square_px wide.
  double margin_px = 25.0;
  double min_depth_m = 0.05;
  double max_depth_m = 0.2;
  double max_tilt_rad = 1.0;
  double min_square_px = 10.0;
  std::uint64_t seed = 1;
  int max_draws = 200000;
  /// Throws sarpd::Error::inOptions("CapturePlanOptions", field, ...).
  void validate() const;
};

/// The mounting the simulator's calibration scenario designs: the board on a bracket clamped to
/// the shaft (the roll link), its centre 20 mm behind the shaft's end and 12 mm off its axis (so
/// the shaft does not hide it), its printed face towards the shaft's proximal end, where the
/// endoscope is, and turned tilt_rad out of the shaft's cross-section about its rows' direction
/// (as dVRK's angled marker mount): turning the roll then turns the board's normal about a cone,
/// which shows the camera the board tilted several ways (what a camera's own calibration needs).
[[nodiscard]] BoardMount shaftBoardMount(const CheckerboardSpec& board, double tilt_rad = 0.0);

/// The board's pose in the camera at joints q.
[[nodiscard]] geometry::Pose boardInCamera(const kinematics::Psm& psm,
                                           const kinematics::PsmJoints& q,
                                           const geometry::Pose& T_cam_base,
                                           const BoardMount& mount);

/// Whether the board is seen whole at T_cam_board under the options' conditions.
[[nodiscard]] bool boardSeenWhole(const camera::CameraModel& camera, const CheckerboardSpec& board,
                                  const geometry::Pose& T_cam_board,
                                  const CapturePlanOptions& options);

/// options.count poses (deterministic per seed). Throws sarpd::Error when max_draws draws give
/// fewer (the board cannot be seen from the joint ranges given).
[[nodiscard]] std::vector<kinematics::PsmJoints> planCapturePoses(
    const kinematics::Psm& psm, const camera::CameraModel& camera, const geometry::Pose& T_cam_base,
    const BoardMount& mount, const CapturePlanOptions& options);

}  // namespace sarpd::calibration

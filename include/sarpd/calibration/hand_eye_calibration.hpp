#pragma once

// Hand-eye calibration with a checkerboard on the tool (docs/architecture.md, paper §III-A, eq.
// 9-10).
//
// Each image's corners z(i, j) and the FK of its joints give, through eq. 9,
//   p_c(i, j) = project(T_cam_base * T_base_link(j) * T_link_board * (s * c_i)),
// with T_link_board the design's mounting corrected by the estimated mounting error (eq. 9's
// T_e^-e) and s the square size. The calibration:
//  1. PnP per image (corners undistorted exactly) gives T_cam_board(j); composed with FK and the
//     design's mounting it gives one hand-eye estimate per image. A rectangular board seen in
//     one image can be read from either end; each image's reading is the one whose estimate
//     agrees with the most others, and an image that agrees with none is rejected.
//  2. The estimates averaged (positions arithmetically, rotations on SO(3): the chordal mean
//     refined by Karcher steps) start
//  3. a Ceres solve of eq. 10 over T_cam_base, the mounting error and s with a Huber loss; an
//     image whose RMS is then far above the others' is rejected with the reason and the solve
//     rerun.
// Data that cannot determine the answer (too few usable images, the tool in one pose, turns
// about one axis only) throws sarpd::Error naming the cause.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::calibration {

struct HandEyeCalibrationOptions {
  /// The Huber loss's scale on each corner's residual (pixels).
  double huber_px = 1.0;
  /// After the solve, an image is rejected when its RMS exceeds both max_image_rms_px and
  /// image_rms_factor times the median image's; the solve then runs again without it.
  double max_image_rms_px = 1.0;
  double image_rms_factor = 3.0;
  /// A PnP whose own RMS is above this is no view of a flat board (pixels).
  double max_pnp_rms_px = 5.0;
  /// An image's right corners are read from the end whose first corner lies within this of
  /// where the left PnP puts it (pixels), and left out when neither does.
  double right_match_px = 20.0;
  /// Per-image estimates agree when within these of each other.
  double agree_translation_m = 0.02;
  double agree_rotation_rad = 0.175;
  int min_images = 3;
  /// The tool's rotations over the used images must span at least this, about at least two
  /// axes (the second axis's share of the turning at least min_second_axis_share).
  double min_rotation_spread_rad = 0.087;
  double min_second_axis_share = 0.001;
  bool estimate_mount = true;
  bool estimate_square = true;
  int max_iterations = 100;
  /// Throws sarpd::Error::inOptions("HandEyeCalibrationOptions", field, ...).
  void validate() const;
};

/// One image's input: the corners found (nullopt: the board was not found) and the FK of its
/// joints at the board's link.
struct CaptureObservation {
  std::optional<std::vector<geometry::Vec2>> corners_px;
  geometry::Pose T_base_link = geometry::Pose::Identity();
  /// The corners found in the right image of a stereo rig (the stereo overload uses them).
  std::optional<std::vector<geometry::Vec2>> right_corners_px;
};

struct ImageReport {
  bool used = false;
  std::string reason;       ///< why not, when not used
  bool reversed = false;    ///< the corners were read from the board's other end
  bool right_used = false;  ///< its right image's corners entered the solve too
  double rms_px = 0.0;      ///< under the final estimate (0 when the board was not found)
  double pnp_rms_px = 0.0;  ///< of the image's own PnP
  /// The image's own hand-eye estimate (step 1), when it has one.
  std::optional<geometry::Pose> T_cam_base_single;
  /// Its board pose from PnP (design square size), in the reading used.
  std::optional<geometry::Pose> T_cam_board;
  /// The corners in the reading used, in the board's order (boardCorners): the left image's
  /// once the image has a PnP pose, the right image's where right_used; empty otherwise.
  std::vector<geometry::Vec2> corners_px;
  std::vector<geometry::Vec2> right_corners_px;
};

struct HandEyeCalibrationResult {
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  geometry::Pose T_cam_base_initial = geometry::Pose::Identity();  ///< the average of step 2
  geometry::Pose T_link_board = geometry::Pose::Identity();        ///< the mounting found
  double square_m = 0.0;
  double rms_px = 0.0;          ///< over every corner of the used images
  double initial_rms_px = 0.0;  ///< the same under step 2's average, the design's mounting
  std::size_t used = 0;
  int iterations = 0;  ///< Ceres's, summed over the solves
  std::vector<ImageReport> images;
};

/// From the left images alone (the paper's method). ImageReport::rms_px is the left image's.
[[nodiscard]] HandEyeCalibrationResult calibrateHandEye(
    const camera::CameraModel& camera, const BoardMount& design,
    std::span<const CaptureObservation> captures, const HandEyeCalibrationOptions& options = {});

/// The same with the right images' corners as well, where found (an image's right corners are
/// read from the end that agrees with its left PnP, and left out when neither end lies within
/// right_match_px of it): eq. 10 over both cameras through the rig's T_right_left, which adds a
/// second view of every board and the stereo baseline's depth. ImageReport::rms_px is then over
/// both images' corners. The steps before the solve use the left images only.
[[nodiscard]] HandEyeCalibrationResult calibrateHandEye(
    const camera::StereoRig& rig, const BoardMount& design,
    std::span<const CaptureObservation> captures, const HandEyeCalibrationOptions& options = {});

/// The RMS reprojection error (pixels) of `corners_px` under a hand-eye, mounting and square.
[[nodiscard]] double reprojectionRms(const camera::CameraModel& camera,
                                     const CheckerboardSpec& board, double square_m,
                                     const geometry::Pose& T_cam_base,
                                     const geometry::Pose& T_base_link,
                                     const geometry::Pose& T_link_board,
                                     const std::vector<geometry::Vec2>& corners_px);

/// The rotation mean on SO(3) of `rotations` (the chordal mean refined by Karcher steps).
[[nodiscard]] geometry::Mat3 meanRotation(std::span<const geometry::Mat3> rotations);

}  // namespace sarpd::calibration

#pragma once

// (Re)initialisation of the hand-eye by PnP (docs/architecture.md): from detected keypoints and
// their positions in the robot base frame (FK), possibly collected over several frames (the same
// hand-eye, different joint configurations, so the points spread in 3D), estimate T_cam_base.
//
// estimateHandEyePnp undistorts the detections exactly (camera::undistortToNormalized, not
// OpenCV's 5 fixed-point steps), runs cv::solvePnPRansac on the normalised coordinates (threshold
// ransac_threshold_px / f), then refines on the inliers by Gauss-Newton on the DISTORTED pixel
// reprojection error with camera::projectFromFrame's left-perturbation Jacobian, re-selecting
// the inliers with the refined pose. The result is rejected (empty, with a reason) when the input
// is too small or degenerate, RANSAC fails, or the pose is implausible: a point behind the camera
// or too far from the prior (the calibrated hand-eye).
//
// PnpInitializer collects the measurements of successive frames and says when there are enough
// to try. needsReinit says when the EKF's corrected hand-eye has drifted so far from the
// calibration that the tracker should re-initialise.

#include <cstddef>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>

namespace sarpd::tracking {

struct PnpOptions {
  /// RANSAC inlier threshold on the reprojection error, pixels (also the final inlier test).
  double ransac_threshold_px = 3.0;
  /// RANSAC confidence and iteration cap (cv::solvePnPRansac).
  double ransac_confidence = 0.999;
  int ransac_iterations = 500;
  /// Fewer finite measurements than this: kTooFewPoints (>= 4).
  std::size_t min_points = 6;
  /// Fewer inliers than this after RANSAC or refinement: kRansacFailed (>= 4).
  std::size_t min_inliers = 6;
  /// The points' second principal standard deviation (their extent across the main direction)
  /// must be at least this, metres; below: kDegenerate (collinear or coincident points).
  double min_spread_m = 0.001;
  /// The result must be within this distance of the prior (translations of T_cam_base, metres)
  /// and this rotation angle of it (radians); beyond: kFarFromPrior.
  double max_translation_from_prior_m = 0.03;
  double max_rotation_from_prior_rad = 0.35;
  /// Gauss-Newton iterations of the refinement (each round).
  int refine_iterations = 20;
  /// Throws sarpd::Error::inOptions("PnpOptions", field, ...).
  void validate() const;
};

enum class PnpStatus {
  kOk,
  kNotReady,      ///< PnpInitializer: not enough frames or points collected yet
  kTooFewPoints,  ///< fewer finite measurements than min_points
  kDegenerate,    ///< collinear or coincident points (spread below min_spread_m)
  kRansacFailed,  ///< no model, or fewer than min_inliers inliers
  kBehindCamera,  ///< the pose puts an inlier behind the camera
  kFarFromPrior,  ///< beyond max_translation_from_prior_m or max_rotation_from_prior_rad
};

[[nodiscard]] std::string_view pnpStatusName(PnpStatus status);

struct PnpResult {
  PnpStatus status = PnpStatus::kNotReady;
  /// The estimate; meaningful only when ok() (otherwise the prior).
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  std::size_t inliers = 0;
  /// Per input measurement: an inlier of the final pose (all false unless ok()).
  std::vector<bool> inlier_mask;
  /// RMS reprojection error over the inliers, pixels per coordinate.
  double rms_reprojection_px = 0.0;
  /// What went wrong, with the numbers ("" when ok()).
  std::string reason;
  [[nodiscard]] bool ok() const { return status == PnpStatus::kOk; }
};

/// The spread of points: the square root of the second largest eigenvalue of their covariance,
/// metres (0 for fewer than 2 points, or collinear points).
[[nodiscard]] double pointSpread(std::span<const KeypointMeasurement> keypoints);

/// T_cam_base from the measurements (any number of frames) seen by `camera`. Non-finite
/// measurements are skipped. Validates the options (throws sarpd::Error); a per-frame failure is
/// the result's status, never an exception.
[[nodiscard]] PnpResult estimateHandEyePnp(const camera::CameraModel& camera,
                                           std::span<const KeypointMeasurement> keypoints,
                                           const geometry::Pose& T_cam_base_prior,
                                           const PnpOptions& options);

struct PnpInitializerOptions {
  /// Ready when at least this many points in all ...
  std::size_t min_points = 12;
  /// ... from at least this many frames ...
  std::size_t min_frames = 3;
  /// ... spread at least this much (pointSpread, metres).
  double min_spread_m = 0.005;
  /// The oldest frames are dropped beyond this many.
  std::size_t max_frames = 10;
  /// Throws sarpd::Error::inOptions("PnpInitializerOptions", field, ...).
  void validate() const;
};

/// Collects the keypoints of successive frames for one tool (one hand-eye).
class PnpInitializer {
 public:
  /// Validates the options (throws sarpd::Error).
  explicit PnpInitializer(const PnpInitializerOptions& options = {});

  /// Adds one frame's kept keypoints; non-finite ones are dropped, and a frame left empty is
  /// not counted.
  void addFrame(std::span<const KeypointMeasurement> keypoints);
  /// Enough frames, points and spread to try estimate().
  [[nodiscard]] bool ready() const;
  [[nodiscard]] std::size_t frameCount() const { return frames_.size(); }
  [[nodiscard]] std::size_t pointCount() const;
  /// All the collected measurements, oldest frame first.
  [[nodiscard]] std::vector<KeypointMeasurement> measurements() const;
  /// estimateHandEyePnp on the collected measurements; kNotReady unless ready().
  [[nodiscard]] PnpResult estimate(const camera::CameraModel& camera,
                                   const geometry::Pose& T_cam_base_prior,
                                   const PnpOptions& options) const;
  void reset();

 private:
  PnpInitializerOptions options_;
  std::deque<std::vector<KeypointMeasurement>> frames_;
};

struct HandEyeReinitOptions {
  /// Re-initialise when the base origin moved more than this in the camera frame (metres) ...
  double max_translation_m = 0.01;
  /// ... or any of |roll|, |pitch|, |yaw| of the relative rotation exceeds this (radians).
  double max_angle_rad = 0.087;
  /// Throws sarpd::Error::inOptions("HandEyeReinitOptions", field, ...).
  void validate() const;
};

/// How far the estimate is from the calibration: |t_est - t_calib| (the base origin in the
/// camera frame) and the roll, pitch, yaw of R_est * R_calib^T (the rotation of the correction
/// T_cam_base = exp(x) * T_cam_base_calib).
struct HandEyeDrift {
  double translation_m = 0.0;
  geometry::Rpy rpy;
};

[[nodiscard]] HandEyeDrift handEyeDrift(const geometry::Pose& T_cam_base_estimate,
                                        const geometry::Pose& T_cam_base_calib);

/// True when the drift exceeds max_translation_m, or |roll|, |pitch| or |yaw| exceeds
/// max_angle_rad (a non-finite estimate is a drift too). Validates the options.
[[nodiscard]] bool needsReinit(const geometry::Pose& T_cam_base_estimate,
                               const geometry::Pose& T_cam_base_calib,
                               const HandEyeReinitOptions& options);

}  // namespace sarpd::tracking

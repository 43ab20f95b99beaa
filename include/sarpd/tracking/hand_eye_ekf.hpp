#pragma once

// The tracker's filter on the hand-eye (docs/architecture.md, paper §II-A after Ye et al. 2016):
// the state is a 6-DoF correction x with T_cam_base = exp(x) * T_cam_base_calib (tangent [rho;
// theta], geometry/se3.hpp), a random walk, updated with the 2D keypoints the template matching
// kept: h(x) = project(camera, exp(x) * T_cam_base_calib * p_base) with p_base = FK(j) * keypoint.
//
// As an error-state filter: the estimate is the pose T_cam_base itself and the covariance is that
// of a LEFT perturbation, T = Exp(delta) * T_cam_base, which is exactly the perturbation
// camera::projectFromFrame gives its J_uv_xi for. Each keypoint is gated by its Mahalanobis
// distance before the batch update. The state is plain data (HandEyeEkfState); the maths that
// changes it lives in the free functions below, as OpenVINS keeps State apart from StateHelper.

#include <cstddef>
#include <optional>
#include <span>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::tracking {

using geometry::Mat6;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;
using geometry::Vec6;

struct HandEyeEkfOptions {
  /// Random walk of the correction per square root of a second: [rho (m); theta (rad)].
  double sigma_translation_per_sqrt_s = 0.002;
  double sigma_rotation_per_sqrt_s = 0.01;
  /// Initial standard deviations (the calibration's uncertainty).
  double initial_sigma_translation_m = 0.01;
  double initial_sigma_rotation_rad = 0.07;
  /// Keypoint measurement noise, pixels (each coordinate).
  double sigma_pixel = 2.0;
  /// A keypoint is used when r^T S^-1 r is at most this (chi-square, 2 degrees of freedom:
  /// 9.21 keeps 99 % of good measurements).
  double gate_chi2 = 9.21;
  /// The same for an edge point's one scalar (1 degree of freedom: 6.63 keeps 99 %).
  double gate_chi2_line = 6.63;
  /// Throws sarpd::Error::inOptions("HandEyeEkfOptions", field, ...).
  void validate() const;
};

/// The filter's state: the corrected hand-eye and the covariance of a left perturbation of it.
struct HandEyeEkfState {
  Pose T_cam_base = Pose::Identity();
  Mat6 P = Mat6::Identity();
};

/// A detected keypoint: where it was found in the image and where the kinematics put it.
struct KeypointMeasurement {
  Vec2 uv;      ///< detected pixel (OpenCV convention)
  Vec3 p_base;  ///< the keypoint in the robot base frame: FK(j) * keypoint
  /// Set for a point found on an edge (a shaft's silhouette): only its position along this image
  /// direction (the edge's normal) is measured, one scalar, gated with gate_chi2_line.
  std::optional<Vec2> normal = std::nullopt;
};

struct HandEyeUpdateReport {
  std::size_t used = 0;
  std::size_t gated = 0;         ///< rejected by the Mahalanobis gate
  std::size_t not_in_view = 0;   ///< the estimate puts the keypoint behind the camera
  double rms_residual_px = 0.0;  ///< over the used keypoints, before the update
};

/// The start: the calibrated hand-eye with the options' initial covariance.
[[nodiscard]] HandEyeEkfState initialHandEyeState(const Pose& T_cam_base_calib,
                                                  const HandEyeEkfOptions& options);

/// The random walk over dt seconds: P += Q dt. Throws sarpd::Error for a negative or non-finite dt.
void predictHandEye(HandEyeEkfState& state, double dt_s, const HandEyeEkfOptions& options);

/// The camera moved by a known T_camnew_camold (a moving endoscope, issue 31): the estimate moves
/// with it (T_cam_base <- T_camnew_camold * T_cam_base) and the covariance of its left
/// perturbation with it, P <- Ad(T) P Ad(T)^T, since T Exp(delta) T_cam_base = Exp(Ad(T) delta) T
/// T_cam_base.
void moveHandEyeCamera(HandEyeEkfState& state, const Pose& T_camnew_camold);

/// One batch update with the keypoints seen by `camera` (the frame of T_cam_base); measurements
/// with a non-finite entry count as gated. State unchanged when none is used.
HandEyeUpdateReport updateHandEye(HandEyeEkfState& state, const camera::CameraModel& camera,
                                  std::span<const KeypointMeasurement> keypoints,
                                  const HandEyeEkfOptions& options);

/// The same with keypoints seen by another eye of the rig (the right camera of a stereo
/// endoscope): h = project(eye_camera, T_eye_cam * T_cam_base * p_base).
HandEyeUpdateReport updateHandEye(HandEyeEkfState& state, const camera::CameraModel& eye_camera,
                                  const Pose& T_eye_cam,
                                  std::span<const KeypointMeasurement> keypoints,
                                  const HandEyeEkfOptions& options);

/// The correction x of the state: T_cam_base = exp(x) * T_cam_base_calib.
[[nodiscard]] Vec6 correctionOf(const HandEyeEkfState& state, const Pose& T_cam_base_calib);

}  // namespace sarpd::tracking

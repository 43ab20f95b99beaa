#pragma once

// The camera model of sarpd: a pinhole camera with OpenCV's lens distortion (the model that
// cv::calibrateCamera estimates and ROS camera_info carries), its projection with Jacobians for
// the estimators, and an exact (Newton) undistortion.
//
// Coordinates: a point p_cam in the camera frame (x right, y down, z forward, metres) has the
// normalised (undistorted) coordinates xy = (x/z, y/z); distortion maps xy to the distorted
// normalised coordinates xy_d; the intrinsics map xy_d to the pixel uv = (fx x_d + cx, fy y_d +
// cy). Pixel (0,0) is the centre of the top-left pixel, as in OpenCV.

#include <array>
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include <sarpd/geometry/types.hpp>

namespace sarpd::camera {

using geometry::Mat23;
using geometry::Mat26;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;
using Mat2 = Eigen::Matrix2d;

/// Pinhole intrinsics in pixels. There is no skew: files with a non-zero skew are rejected.
struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  /// The 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1].
  [[nodiscard]] Eigen::Matrix3d matrix() const;
  /// Normalised image coordinates -> pixel.
  [[nodiscard]] Vec2 toPixel(const Vec2& xy) const { return {fx * xy.x() + cx, fy * xy.y() + cy}; }
  /// Pixel -> normalised image coordinates.
  [[nodiscard]] Vec2 toNormalized(const Vec2& uv) const {
    return {(uv.x() - cx) / fx, (uv.y() - cy) / fy};
  }

  friend bool operator==(const Intrinsics&, const Intrinsics&) = default;
};

/// OpenCV's distortion models by their ROS names: "plumb_bob" (k1 k2 p1 p2 k3) and
/// "rational_polynomial" (k1 k2 p1 p2 k3 k4 k5 k6). kNone is an ideal pinhole.
enum class DistortionModel { kNone, kPlumbBob, kRationalPolynomial };

/// "none", "plumb_bob", "rational_polynomial".
[[nodiscard]] std::string_view distortionModelName(DistortionModel model);
/// The inverse of distortionModelName; "" is kNone too. nullopt for any other name.
[[nodiscard]] std::optional<DistortionModel> distortionModelFromName(std::string_view name);
/// How many coefficients a model uses: 0, 5, 8.
[[nodiscard]] int distortionCoefficientCount(DistortionModel model);

/// Lens distortion. k holds k1 k2 p1 p2 k3 k4 k5 k6 in OpenCV's order; the coefficients a model
/// does not use must be 0 (CameraModel::validate checks it).
struct Distortion {
  DistortionModel model = DistortionModel::kNone;
  std::array<double, 8> k{};

  [[nodiscard]] static Distortion plumbBob(double k1, double k2, double p1, double p2, double k3);
  [[nodiscard]] static Distortion rationalPolynomial(double k1, double k2, double p1, double p2,
                                                     double k3, double k4, double k5, double k6);

  friend bool operator==(const Distortion&, const Distortion&) = default;
};

/// One camera: image size in pixels, intrinsics, distortion.
struct CameraModel {
  int width = 0;
  int height = 0;
  Intrinsics K;
  Distortion D;

  /// Throws sarpd::Error naming the field ("CameraModel.K.fx: ...") unless the size is
  /// positive, the focal lengths finite and positive, the principal point and every coefficient
  /// finite, and the coefficients the model does not use are 0.
  void validate() const;

  friend bool operator==(const CameraModel&, const CameraModel&) = default;
};

/// The same lens on a resampled sensor of width x height pixels: fx, fy scaled by the size
/// ratios, pixel centres mapped as (c + 0.5) s - 0.5, distortion unchanged (it acts on
/// normalised coordinates). Throws sarpd::Error for a size that is not positive.
[[nodiscard]] CameraModel resampled(const CameraModel& camera, int width, int height);

/// OpenCV's distortion of normalised coordinates (the model of cv::projectPoints):
///   r2 = x^2 + y^2,  radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
///   x_d = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
///   y_d = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
/// J_out_xy = d xy_d / d xy.
[[nodiscard]] Vec2 distortNormalized(const Distortion& D, const Vec2& xy_undistorted,
                                     Mat2* J_out_xy = nullptr);

/// Pixel of a point in the camera frame; nullopt when it is not in front of the camera
/// (z <= 1e-9 m). J_uv_p = d uv / d p_cam. Equals cv::projectPoints with rvec = tvec = 0.
[[nodiscard]] std::optional<Vec2> project(const CameraModel& camera, const Vec3& p_cam,
                                          Mat23* J_uv_p = nullptr);

/// Pixel of a point given in a reference frame: uv = project(T_cam_ref * p_ref).
///   J_uv_p  = d uv / d p_ref.
///   J_uv_xi = d uv / d xi, where xi = [rho; theta] is a LEFT perturbation of the pose:
///             T_cam_ref <- se3Exp(xi) * T_cam_ref. This is the tracker's hand-eye correction
///             form T_cam_base = exp(x) * T_cam_base_calib, so the EKF's x is this xi. (Note it is
///             the opposite side from geometry's own T (+) tau = T * Exp(tau).)
[[nodiscard]] std::optional<Vec2> projectFromFrame(const CameraModel& camera, const Pose& T_cam_ref,
                                                   const Vec3& p_ref, Mat23* J_uv_p = nullptr,
                                                   Mat26* J_uv_xi = nullptr);

/// Solves distortNormalized(D, xy) = xy_distorted for xy by Newton's method on the analytic
/// Jacobian, starting at xy_seed (xy_distorted itself is a good seed; a neighbouring pixel's
/// answer is a better one). Converges to |residual| <= 1e-12 in normalised units (typically
/// 1e-16 after 3 to 6 steps); nullopt when it does not, or when the answer lies where the lens
/// model folds over (det J <= 0 or radial factor <= 0: not a physical preimage).
[[nodiscard]] std::optional<Vec2> undistortNormalized(const Distortion& D, const Vec2& xy_distorted,
                                                      const Vec2& xy_seed);

/// Distorted pixel -> undistorted normalised coordinates (the exact inverse of project up to the
/// depth). More accurate than cv::undistortPoints' default 5 fixed-point steps.
[[nodiscard]] std::optional<Vec2> undistortToNormalized(const CameraModel& camera,
                                                        const Vec2& uv_distorted);

/// Distorted pixel -> the pixel of an ideal pinhole camera K_pinhole seeing the same ray.
[[nodiscard]] std::optional<Vec2> undistortPixel(const CameraModel& camera,
                                                 const Vec2& uv_distorted,
                                                 const Intrinsics& K_pinhole);

}  // namespace sarpd::camera

#include <cmath>
#include <string>

#include <fmt/format.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>

#include "distortion_core.hpp"
#include "validate_camera.hpp"

namespace sarpd::camera {

namespace {

// Points closer to the image plane than this are "not in front of the camera".
constexpr double kMinDepth = 1e-9;

// Newton undistortion: stop when the residual is at rounding level, accept up to kAcceptResidual
// (normalised units, i.e. about 1e-9 px for a 1000 px focal length).
constexpr int kMaxNewtonIterations = 30;
constexpr int kMaxStepHalvings = 12;
constexpr double kStopResidual = 1e-15;
constexpr double kAcceptResidual = 1e-12;

struct DistortResult {
  double xd = 0.0;
  double yd = 0.0;
  double radial = 1.0;
  // d(xd, yd) / d(x, y), row-major.
  double j00 = 1.0, j01 = 0.0, j10 = 0.0, j11 = 1.0;
};

// The distortion on plain doubles: the distortion maps call it millions of times.
DistortResult distortCore(const Distortion& D, double x, double y) {
  DistortResult out;
  if (D.model == DistortionModel::kNone) {
    out.xd = x;
    out.yd = y;
    return out;
  }
  const auto& k = D.k;
  const double k4 = D.model == DistortionModel::kRationalPolynomial ? k[5] : 0.0;
  const double k5 = D.model == DistortionModel::kRationalPolynomial ? k[6] : 0.0;
  const double k6 = D.model == DistortionModel::kRationalPolynomial ? k[7] : 0.0;
  const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4];

  const double r2 = x * x + y * y;
  const double num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double radial = num / den;
  // d radial / d r2 by the quotient rule.
  const double dnum = k1 + r2 * (2.0 * k2 + r2 * 3.0 * k3);
  const double dden = k4 + r2 * (2.0 * k5 + r2 * 3.0 * k6);
  const double dradial = (dnum * den - num * dden) / (den * den);

  const double xy = x * y;
  out.radial = radial;
  out.xd = x * radial + 2.0 * p1 * xy + p2 * (r2 + 2.0 * x * x);
  out.yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * xy;
  // d r2 / dx = 2x, d r2 / dy = 2y.
  out.j00 = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
  out.j01 = 2.0 * xy * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
  out.j10 = 2.0 * xy * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
  out.j11 = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
  return out;
}

bool isFinite(double v) {
  return std::isfinite(v);
}

}  // namespace

Eigen::Matrix3d Intrinsics::matrix() const {
  Eigen::Matrix3d K;
  K << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return K;
}

std::string_view distortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kPlumbBob:
      return "plumb_bob";
    case DistortionModel::kRationalPolynomial:
      return "rational_polynomial";
  }
  return "none";
}

std::optional<DistortionModel> distortionModelFromName(std::string_view name) {
  if (name.empty() || name == "none") return DistortionModel::kNone;
  if (name == "plumb_bob") return DistortionModel::kPlumbBob;
  if (name == "rational_polynomial") return DistortionModel::kRationalPolynomial;
  return std::nullopt;
}

int distortionCoefficientCount(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return 0;
    case DistortionModel::kPlumbBob:
      return 5;
    case DistortionModel::kRationalPolynomial:
      return 8;
  }
  return 0;
}

Distortion Distortion::plumbBob(double k1, double k2, double p1, double p2, double k3) {
  return {DistortionModel::kPlumbBob, {k1, k2, p1, p2, k3, 0.0, 0.0, 0.0}};
}

Distortion Distortion::rationalPolynomial(double k1, double k2, double p1, double p2, double k3,
                                          double k4, double k5, double k6) {
  return {DistortionModel::kRationalPolynomial, {k1, k2, p1, p2, k3, k4, k5, k6}};
}

namespace detail {

void validateCameraModel(const CameraModel& camera, std::string_view options_type,
                         std::string_view prefix) {
  const auto field = [&](std::string_view name) { return fmt::format("{}{}", prefix, name); };
  if (camera.width <= 0)
    throw Error::inOptions(options_type, field("width"),
                           fmt::format("must be positive, got {}", camera.width));
  if (camera.height <= 0)
    throw Error::inOptions(options_type, field("height"),
                           fmt::format("must be positive, got {}", camera.height));
  const auto focal = [&](std::string_view name, double f) {
    if (!isFinite(f) || f <= 0.0)
      throw Error::inOptions(options_type, field(name),
                             fmt::format("must be finite and positive, got {}", f));
  };
  focal("K.fx", camera.K.fx);
  focal("K.fy", camera.K.fy);
  if (!isFinite(camera.K.cx))
    throw Error::inOptions(options_type, field("K.cx"),
                           fmt::format("must be finite, got {}", camera.K.cx));
  if (!isFinite(camera.K.cy))
    throw Error::inOptions(options_type, field("K.cy"),
                           fmt::format("must be finite, got {}", camera.K.cy));
  const int used = distortionCoefficientCount(camera.D.model);
  for (std::size_t i = 0; i < camera.D.k.size(); ++i) {
    const double v = camera.D.k[i];
    const std::string name = field(fmt::format("D.k[{}]", i));
    if (!isFinite(v))
      throw Error::inOptions(options_type, name, fmt::format("must be finite, got {}", v));
    if (static_cast<int>(i) >= used && v != 0.0)
      throw Error::inOptions(
          options_type, name,
          fmt::format("must be 0 for the {} model (it uses {} coefficients), got {}",
                      distortionModelName(camera.D.model), used, v));
  }
}

}  // namespace detail

void CameraModel::validate() const {
  detail::validateCameraModel(*this, "CameraModel", "");
}

Vec2 distortNormalized(const Distortion& D, const Vec2& xy_undistorted, Mat2* J_out_xy) {
  const DistortResult r = distortCore(D, xy_undistorted.x(), xy_undistorted.y());
  if (J_out_xy != nullptr) *J_out_xy << r.j00, r.j01, r.j10, r.j11;
  return {r.xd, r.yd};
}

std::optional<Vec2> project(const CameraModel& camera, const Vec3& p_cam, Mat23* J_uv_p) {
  const double z = p_cam.z();
  if (!(z > kMinDepth)) return std::nullopt;  // also rejects NaN
  const double inv_z = 1.0 / z;
  const double x = p_cam.x() * inv_z;
  const double y = p_cam.y() * inv_z;
  const DistortResult d = distortCore(camera.D, x, y);
  const Vec2 uv(camera.K.fx * d.xd + camera.K.cx, camera.K.fy * d.yd + camera.K.cy);
  if (J_uv_p != nullptr) {
    // uv = K(distort(p_xy / z)): chain rule through the perspective division.
    Mat23 J_xy_p;
    J_xy_p << inv_z, 0.0, -x * inv_z, 0.0, inv_z, -y * inv_z;
    Mat2 J_uv_xy;
    J_uv_xy << camera.K.fx * d.j00, camera.K.fx * d.j01, camera.K.fy * d.j10, camera.K.fy * d.j11;
    *J_uv_p = J_uv_xy * J_xy_p;
  }
  return uv;
}

std::optional<Vec2> projectFromFrame(const CameraModel& camera, const Pose& T_cam_ref,
                                     const Vec3& p_ref, Mat23* J_uv_p, Mat26* J_uv_xi) {
  const Vec3 p_cam = T_cam_ref * p_ref;
  Mat23 J_uv_pcam;
  const bool want_j = J_uv_p != nullptr || J_uv_xi != nullptr;
  const std::optional<Vec2> uv = project(camera, p_cam, want_j ? &J_uv_pcam : nullptr);
  if (!uv) return std::nullopt;
  if (J_uv_p != nullptr) *J_uv_p = J_uv_pcam * T_cam_ref.linear();
  if (J_uv_xi != nullptr) {
    // Exp(xi) * p_cam = p_cam + rho + theta x p_cam + O(|xi|^2), so
    // d p_cam / d xi = [I, -hat(p_cam)].
    Eigen::Matrix<double, 3, 6> J_pcam_xi;
    J_pcam_xi.leftCols<3>().setIdentity();
    J_pcam_xi.rightCols<3>() << 0.0, p_cam.z(), -p_cam.y(), -p_cam.z(), 0.0, p_cam.x(), p_cam.y(),
        -p_cam.x(), 0.0;
    *J_uv_xi = J_uv_pcam * J_pcam_xi;
  }
  return uv;
}

namespace detail {

bool undistortCore(const Distortion& D, double tx, double ty, double& x, double& y) {
  if (!isFinite(tx) || !isFinite(ty)) return false;
  if (D.model == DistortionModel::kNone) {
    x = tx;
    y = ty;
    return true;
  }
  if (!isFinite(x) || !isFinite(y)) {
    x = tx;
    y = ty;
  }
  DistortResult d = distortCore(D, x, y);
  double fx = d.xd - tx;
  double fy = d.yd - ty;
  double residual2 = fx * fx + fy * fy;
  // Rounding level of the residual grows with the coordinates.
  const double stop = kStopResidual * (1.0 + std::abs(tx) + std::abs(ty));
  for (int it = 0; it < kMaxNewtonIterations && residual2 > stop * stop; ++it) {
    const double det = d.j00 * d.j11 - d.j01 * d.j10;
    if (!(std::abs(det) > 1e-300)) return false;
    // Newton step: J * step = -f.
    const double sx = -(d.j11 * fx - d.j01 * fy) / det;
    const double sy = -(-d.j10 * fx + d.j00 * fy) / det;
    // Backtrack when the full step does not reduce the residual (far seeds, strong distortion);
    // once the residual is acceptable a failed full step just means rounding level.
    const int halvings = residual2 > kAcceptResidual * kAcceptResidual ? kMaxStepHalvings : 0;
    double t = 1.0;
    bool improved = false;
    for (int h = 0; h <= halvings; ++h, t *= 0.5) {
      const DistortResult dn = distortCore(D, x + t * sx, y + t * sy);
      const double fxn = dn.xd - tx;
      const double fyn = dn.yd - ty;
      const double rn2 = fxn * fxn + fyn * fyn;
      if (rn2 < residual2) {
        x += t * sx;
        y += t * sy;
        d = dn;
        fx = fxn;
        fy = fyn;
        residual2 = rn2;
        improved = true;
        break;
      }
    }
    if (!improved) break;  // at rounding level, or stuck
  }
  const double det = d.j00 * d.j11 - d.j01 * d.j10;
  return residual2 <= kAcceptResidual * kAcceptResidual && det > 0.0 && d.radial > 0.0;
}

}  // namespace detail

std::optional<Vec2> undistortNormalized(const Distortion& D, const Vec2& xy_distorted,
                                        const Vec2& xy_seed) {
  double x = xy_seed.x();
  double y = xy_seed.y();
  if (!detail::undistortCore(D, xy_distorted.x(), xy_distorted.y(), x, y)) return std::nullopt;
  return Vec2(x, y);
}

std::optional<Vec2> undistortToNormalized(const CameraModel& camera, const Vec2& uv_distorted) {
  const Vec2 xy_d = camera.K.toNormalized(uv_distorted);
  return undistortNormalized(camera.D, xy_d, xy_d);
}

std::optional<Vec2> undistortPixel(const CameraModel& camera, const Vec2& uv_distorted,
                                   const Intrinsics& K_pinhole) {
  const std::optional<Vec2> xy = undistortToNormalized(camera, uv_distorted);
  if (!xy) return std::nullopt;
  return K_pinhole.toPixel(*xy);
}

CameraModel resampled(const CameraModel& camera, int width, int height) {
  if (width <= 0 || height <= 0)
    throw Error(fmt::format("resampled: the size must be positive, got {}x{}", width, height));
  const double sx = static_cast<double>(width) / camera.width;
  const double sy = static_cast<double>(height) / camera.height;
  CameraModel out = camera;
  out.width = width;
  out.height = height;
  out.K.fx = camera.K.fx * sx;
  out.K.fy = camera.K.fy * sy;
  out.K.cx = (camera.K.cx + 0.5) * sx - 0.5;
  out.K.cy = (camera.K.cy + 0.5) * sy - 0.5;
  return out;
}

}  // namespace sarpd::camera

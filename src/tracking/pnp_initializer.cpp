// PnP (re)initialisation of the hand-eye (pnp_initializer.hpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/pnp_initializer.hpp>

namespace sarpd::tracking {

namespace {

void requirePositive(const char* type, double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error::inOptions(type, field, fmt::format("must be finite and > 0, got {}", v));
}

PnpResult failure(PnpStatus status, std::string reason, const Pose& prior, std::size_t n) {
  PnpResult r;
  r.status = status;
  r.T_cam_base = prior;
  r.inlier_mask.assign(n, false);
  r.reason = std::move(reason);
  return r;
}

/// The pixel residuals of the measurements `used` under T; nullopt entries are behind the camera.
std::vector<std::optional<Vec2>> residuals(const camera::CameraModel& camera, const Pose& T,
                                           std::span<const KeypointMeasurement> k,
                                           const std::vector<std::size_t>& used) {
  std::vector<std::optional<Vec2>> out;
  out.reserve(used.size());
  for (std::size_t i : used) {
    const auto uv = camera::projectFromFrame(camera, T, k[i].p_base);
    out.push_back(uv ? std::optional<Vec2>(k[i].uv - *uv) : std::nullopt);
  }
  return out;
}

double sumSquares(const camera::CameraModel& camera, const Pose& T,
                  std::span<const KeypointMeasurement> k, const std::vector<std::size_t>& set) {
  double s = 0.0;
  for (const auto& r : residuals(camera, T, k, set)) {
    if (!r) return std::numeric_limits<double>::infinity();
    s += r->squaredNorm();
  }
  return s;
}

/// Levenberg-Marquardt on the distorted pixel reprojection error of `set`, updating
/// T <- Exp(delta) * T (the perturbation of projectFromFrame's J_uv_xi).
Pose refine(const camera::CameraModel& camera, Pose T, std::span<const KeypointMeasurement> k,
            const std::vector<std::size_t>& set, int iterations) {
  double cost = sumSquares(camera, T, k, set);
  double lambda = 1e-6;
  for (int it = 0; it < iterations && std::isfinite(cost); ++it) {
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (std::size_t i : set) {
      geometry::Mat26 J;
      const auto uv = camera::projectFromFrame(camera, T, k[i].p_base, nullptr, &J);
      if (!uv) return T;
      H += J.transpose() * J;
      g += J.transpose() * (k[i].uv - *uv);
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Mat6 A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      const Vec6 delta = A.ldlt().solve(g);
      if (!delta.allFinite()) return T;
      const Pose candidate = geometry::se3Exp(delta) * T;
      const double c = sumSquares(camera, candidate, k, set);
      if (c <= cost) {
        improved = true;
        const bool converged = delta.norm() < 1e-12 || cost - c <= 1e-14 * (1.0 + cost);
        T = candidate;
        cost = c;
        lambda = std::max(lambda * 0.1, 1e-12);
        if (converged) return T;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return T;
}

Pose poseFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  geometry::Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R(r, c) = R_cv.at<double>(r, c);
  return geometry::makePose(R, Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

// rvec and tvec (CV_64F) of a pose, for OpenCV's extrinsic guess.
void rvecTvecFromPose(const Pose& T, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat R_cv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R_cv.at<double>(r, c) = T.linear()(r, c);
  cv::Rodrigues(R_cv, rvec);
  tvec = (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
}

// One RANSAC of OpenCV on normalised coordinates (K = I, no distortion; the threshold in those
// units). With `guess`, each minimal set's iterative solve starts from it (useExtrinsicGuess).
// The pose, or nothing; the inliers' indices into `object`.
std::optional<Pose> ransacPose(const std::vector<cv::Point3d>& object,
                               const std::vector<cv::Point2d>& normalised, double threshold,
                               const PnpOptions& options, const Pose* guess,
                               std::vector<int>& inliers, std::string& error) {
  cv::Mat rvec;
  cv::Mat tvec;
  if (guess != nullptr) rvecTvecFromPose(*guess, rvec, tvec);
  inliers.clear();
  bool found = false;
  try {
    found = cv::solvePnPRansac(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec,
                               tvec, guess != nullptr, options.ransac_iterations,
                               static_cast<float>(threshold), options.ransac_confidence, inliers,
                               cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception& e) {
    error = fmt::format("cv::solvePnPRansac: {}", e.what());
    return std::nullopt;
  }
  if (!found || rvec.empty() || tvec.empty()) {
    inliers.clear();
    return std::nullopt;
  }
  rvec.convertTo(rvec, CV_64F);
  tvec.convertTo(tvec, CV_64F);
  return poseFromRvecTvec(rvec, tvec);
}

// The first of `set` that T puts behind the camera (z <= 0), if any.
std::optional<std::size_t> firstBehindCamera(const Pose& T,
                                             std::span<const KeypointMeasurement> keypoints,
                                             const std::vector<std::size_t>& set) {
  for (std::size_t i : set)
    if ((T * keypoints[i].p_base).z() <= 0.0) return i;
  return std::nullopt;
}

double rotationFromPrior(const Pose& T, const Pose& prior) {
  return geometry::rotationAngle(T.linear() * prior.linear().transpose());
}

}  // namespace

void PnpOptions::validate() const {
  constexpr const char* kType = "PnpOptions";
  requirePositive(kType, ransac_threshold_px, "ransac_threshold_px");
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0))
    throw Error::inOptions(kType, "ransac_confidence",
                           fmt::format("must be in (0, 1), got {}", ransac_confidence));
  if (ransac_iterations < 1)
    throw Error::inOptions(kType, "ransac_iterations",
                           fmt::format("must be at least 1, got {}", ransac_iterations));
  if (min_points < 4)
    throw Error::inOptions(kType, "min_points",
                           fmt::format("must be at least 4, got {}", min_points));
  if (min_inliers < 4)
    throw Error::inOptions(kType, "min_inliers",
                           fmt::format("must be at least 4, got {}", min_inliers));
  if (!(std::isfinite(min_spread_m) && min_spread_m >= 0.0))
    throw Error::inOptions(kType, "min_spread_m",
                           fmt::format("must be finite and >= 0, got {}", min_spread_m));
  requirePositive(kType, max_translation_from_prior_m, "max_translation_from_prior_m");
  requirePositive(kType, max_rotation_from_prior_rad, "max_rotation_from_prior_rad");
  if (refine_iterations < 0)
    throw Error::inOptions(kType, "refine_iterations",
                           fmt::format("must be >= 0, got {}", refine_iterations));
}

std::string_view pnpStatusName(PnpStatus status) {
  switch (status) {
    case PnpStatus::kOk:
      return "ok";
    case PnpStatus::kNotReady:
      return "not ready";
    case PnpStatus::kTooFewPoints:
      return "too few points";
    case PnpStatus::kDegenerate:
      return "degenerate points";
    case PnpStatus::kRansacFailed:
      return "RANSAC failed";
    case PnpStatus::kBehindCamera:
      return "behind the camera";
    case PnpStatus::kFarFromPrior:
      return "too far from the prior";
  }
  return "unknown";
}

double pointSpread(std::span<const KeypointMeasurement> keypoints) {
  if (keypoints.size() < 2) return 0.0;
  Vec3 mean = Vec3::Zero();
  for (const KeypointMeasurement& k : keypoints)
    mean += k.p_base;
  mean /= static_cast<double>(keypoints.size());
  geometry::Mat3 C = geometry::Mat3::Zero();
  for (const KeypointMeasurement& k : keypoints)
    C += (k.p_base - mean) * (k.p_base - mean).transpose();
  C /= static_cast<double>(keypoints.size());
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<geometry::Mat3>(C, Eigen::EigenvaluesOnly)
                      .eigenvalues();  // ascending
  return std::sqrt(std::max(0.0, ev(1)));
}

PnpResult estimateHandEyePnp(const camera::CameraModel& camera,
                             std::span<const KeypointMeasurement> keypoints,
                             const Pose& T_cam_base_prior, const PnpOptions& options) {
  options.validate();
  const std::size_t n = keypoints.size();

  // The usable measurements, undistorted exactly.
  std::vector<std::size_t> used;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> normalised;
  std::vector<KeypointMeasurement> used_points;
  for (std::size_t i = 0; i < n; ++i) {
    const KeypointMeasurement& k = keypoints[i];
    if (!k.uv.allFinite() || !k.p_base.allFinite()) continue;
    const auto xy = camera::undistortToNormalized(camera, k.uv);
    if (!xy) continue;
    used.push_back(i);
    used_points.push_back(k);
    object.emplace_back(k.p_base.x(), k.p_base.y(), k.p_base.z());
    normalised.emplace_back(xy->x(), xy->y());
  }
  if (used.size() < options.min_points)
    return failure(PnpStatus::kTooFewPoints,
                   fmt::format("{} usable keypoints of {}, need at least {}", used.size(), n,
                               options.min_points),
                   T_cam_base_prior, n);
  const double spread = pointSpread(used_points);
  if (!(spread >= options.min_spread_m))
    return failure(PnpStatus::kDegenerate,
                   fmt::format("the points are collinear or coincident: spread {:.3g} mm, need "
                               "at least {:.3g} mm",
                               1e3 * spread, 1e3 * options.min_spread_m),
                   T_cam_base_prior, n);

  // RANSAC on normalised coordinates: the threshold in those units.
  const double f = std::sqrt(camera.K.fx * camera.K.fy);
  const double threshold = options.ransac_threshold_px / f;
  std::vector<int> ransac_inliers;
  std::string ransac_error;
  std::optional<Pose> ransac =
      ransacPose(object, normalised, threshold, options, nullptr, ransac_inliers, ransac_error);
  const auto setOf = [&](const std::vector<int>& inliers) {
    std::vector<std::size_t> out;
    for (int j : inliers)
      out.push_back(used[static_cast<std::size_t>(j)]);
    return out;
  };
  // A minimal set's iterative solve can settle on the mirror pose, with the tool behind the
  // camera (a clang build of tracking_test met one in its 100 PnP trials). From the prior it
  // settles near the prior: RANSAC runs again from there, and only then is the pose refused.
  if (ransac && ransac_inliers.size() >= options.min_inliers &&
      firstBehindCamera(*ransac, keypoints, setOf(ransac_inliers))) {
    std::vector<int> retry_inliers;
    std::optional<Pose> retry = ransacPose(object, normalised, threshold, options,
                                           &T_cam_base_prior, retry_inliers, ransac_error);
    if (retry && retry_inliers.size() >= options.min_inliers &&
        !firstBehindCamera(*retry, keypoints, setOf(retry_inliers))) {
      ransac = retry;
      ransac_inliers = std::move(retry_inliers);
    }
  }
  if (!ransac_error.empty() && !ransac)
    return failure(PnpStatus::kRansacFailed, ransac_error, T_cam_base_prior, n);
  if (!ransac || ransac_inliers.size() < options.min_inliers)
    return failure(PnpStatus::kRansacFailed,
                   fmt::format("RANSAC found {} inliers of {} (threshold {} px), need {}",
                               ransac_inliers.size(), used.size(), options.ransac_threshold_px,
                               options.min_inliers),
                   T_cam_base_prior, n);
  Pose T = *ransac;
  std::vector<std::size_t> set = setOf(ransac_inliers);
  if (const std::optional<std::size_t> i = firstBehindCamera(T, keypoints, set))
    return failure(PnpStatus::kBehindCamera,
                   fmt::format("the RANSAC pose puts keypoint {} behind the camera", *i),
                   T_cam_base_prior, n);

  // Refine on the inliers in distorted pixels; re-select the inliers with the refined pose.
  const double threshold_sq = options.ransac_threshold_px * options.ransac_threshold_px;
  for (int round = 0; round < 4; ++round) {
    T = refine(camera, T, keypoints, set, options.refine_iterations);
    std::vector<std::size_t> next;
    const auto r = residuals(camera, T, keypoints, used);
    for (std::size_t j = 0; j < used.size(); ++j)
      if (r[j] && r[j]->squaredNorm() <= threshold_sq) next.push_back(used[j]);
    if (next == set) break;
    set = std::move(next);
    if (set.size() < options.min_inliers) break;
  }
  if (set.size() < options.min_inliers)
    return failure(PnpStatus::kRansacFailed,
                   fmt::format("{} inliers after refinement (threshold {} px), need {}", set.size(),
                               options.ransac_threshold_px, options.min_inliers),
                   T_cam_base_prior, n);
  for (std::size_t i : set) {
    if ((T * keypoints[i].p_base).z() <= 0.0)
      return failure(PnpStatus::kBehindCamera,
                     fmt::format("the refined pose puts keypoint {} behind the camera", i),
                     T_cam_base_prior, n);
  }

  const double dt = (T.translation() - T_cam_base_prior.translation()).norm();
  const double dr = rotationFromPrior(T, T_cam_base_prior);
  if (!(dt <= options.max_translation_from_prior_m && dr <= options.max_rotation_from_prior_rad))
    return failure(
        PnpStatus::kFarFromPrior,
        fmt::format("the pose is {:.1f} mm and {:.1f} deg from the prior, at most {:.1f} "
                    "mm and {:.1f} deg allowed",
                    1e3 * dt, dr * 180.0 / std::numbers::pi,
                    1e3 * options.max_translation_from_prior_m,
                    options.max_rotation_from_prior_rad * 180.0 / std::numbers::pi),
        T_cam_base_prior, n);

  PnpResult result;
  result.status = PnpStatus::kOk;
  result.T_cam_base = T;
  result.inliers = set.size();
  result.inlier_mask.assign(n, false);
  for (std::size_t i : set)
    result.inlier_mask[i] = true;
  result.rms_reprojection_px =
      std::sqrt(sumSquares(camera, T, keypoints, set) / (2.0 * static_cast<double>(set.size())));
  return result;
}

void PnpInitializerOptions::validate() const {
  constexpr const char* kType = "PnpInitializerOptions";
  if (min_points < 4)
    throw Error::inOptions(kType, "min_points",
                           fmt::format("must be at least 4, got {}", min_points));
  if (min_frames < 1) throw Error::inOptions(kType, "min_frames", "must be at least 1, got 0");
  if (max_frames < min_frames)
    throw Error::inOptions(
        kType, "max_frames",
        fmt::format("must be at least min_frames ({}), got {}", min_frames, max_frames));
  if (!(std::isfinite(min_spread_m) && min_spread_m >= 0.0))
    throw Error::inOptions(kType, "min_spread_m",
                           fmt::format("must be finite and >= 0, got {}", min_spread_m));
}

PnpInitializer::PnpInitializer(const PnpInitializerOptions& options) : options_(options) {
  options_.validate();
}

void PnpInitializer::addFrame(std::span<const KeypointMeasurement> keypoints) {
  std::vector<KeypointMeasurement> frame;
  for (const KeypointMeasurement& k : keypoints)
    if (k.uv.allFinite() && k.p_base.allFinite()) frame.push_back(k);
  if (frame.empty()) return;
  frames_.push_back(std::move(frame));
  while (frames_.size() > options_.max_frames)
    frames_.pop_front();
}

std::size_t PnpInitializer::pointCount() const {
  std::size_t n = 0;
  for (const auto& f : frames_)
    n += f.size();
  return n;
}

std::vector<KeypointMeasurement> PnpInitializer::measurements() const {
  std::vector<KeypointMeasurement> all;
  all.reserve(pointCount());
  for (const auto& f : frames_)
    all.insert(all.end(), f.begin(), f.end());
  return all;
}

bool PnpInitializer::ready() const {
  return frames_.size() >= options_.min_frames && pointCount() >= options_.min_points &&
         pointSpread(measurements()) >= options_.min_spread_m;
}

PnpResult PnpInitializer::estimate(const camera::CameraModel& camera, const Pose& T_cam_base_prior,
                                   const PnpOptions& options) const {
  if (!ready())
    return failure(
        PnpStatus::kNotReady,
        fmt::format("{} frames and {} points collected, need {} and {} (spread {:.3g} "
                    "mm, need {:.3g} mm)",
                    frames_.size(), pointCount(), options_.min_frames, options_.min_points,
                    1e3 * pointSpread(measurements()), 1e3 * options_.min_spread_m),
        T_cam_base_prior, pointCount());
  return estimateHandEyePnp(camera, measurements(), T_cam_base_prior, options);
}

void PnpInitializer::reset() {
  frames_.clear();
}

void HandEyeReinitOptions::validate() const {
  constexpr const char* kType = "HandEyeReinitOptions";
  requirePositive(kType, max_translation_m, "max_translation_m");
  requirePositive(kType, max_angle_rad, "max_angle_rad");
}

HandEyeDrift handEyeDrift(const Pose& T_cam_base_estimate, const Pose& T_cam_base_calib) {
  HandEyeDrift d;
  d.translation_m = (T_cam_base_estimate.translation() - T_cam_base_calib.translation()).norm();
  d.rpy = geometry::rpyFromRotation(T_cam_base_estimate.linear() *
                                    T_cam_base_calib.linear().transpose());
  return d;
}

bool needsReinit(const Pose& T_cam_base_estimate, const Pose& T_cam_base_calib,
                 const HandEyeReinitOptions& options) {
  options.validate();
  if (!T_cam_base_estimate.matrix().allFinite()) return true;
  const HandEyeDrift d = handEyeDrift(T_cam_base_estimate, T_cam_base_calib);
  const double a = options.max_angle_rad;
  // Written so that a NaN drift counts as exceeding.
  return !(d.translation_m <= options.max_translation_m && std::abs(d.rpy.roll) <= a &&
           std::abs(d.rpy.pitch) <= a && std::abs(d.rpy.yaw) <= a);
}

}  // namespace sarpd::tracking

// Stereo calibration over OpenCV (stereo_calibration.hpp).

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>

#include <sarpd/calibration/stereo_calibration.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>

#include "view_rejection.hpp"

namespace sarpd::calibration {

void StereoCalibrationOptions::validate() const {
  constexpr const char* kOptions = "StereoCalibrationOptions";
  if (!(std::isfinite(max_view_rms_px) && max_view_rms_px > 0.0))
    throw Error::inOptions(kOptions, "max_view_rms_px", "must be finite and > 0");
  if (!(std::isfinite(view_rms_factor) && view_rms_factor >= 1.0))
    throw Error::inOptions(kOptions, "view_rms_factor", "must be >= 1");
  if (min_views < 3)
    throw Error::inOptions(kOptions, "min_views", fmt::format("must be >= 3, got {}", min_views));
}

namespace {

std::vector<cv::Point2f> points(const std::vector<geometry::Vec2>& corners) {
  std::vector<cv::Point2f> out;
  for (const geometry::Vec2& c : corners)
    out.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  return out;
}

camera::CameraModel cameraFrom(const cv::Mat& K, const cv::Mat& D, int width, int height,
                               bool rational) {
  camera::CameraModel c;
  c.width = width;
  c.height = height;
  c.K = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2)};
  const auto d = [&](int i) { return i < static_cast<int>(D.total()) ? D.at<double>(i) : 0.0; };
  c.D = rational
            ? camera::Distortion::rationalPolynomial(d(0), d(1), d(2), d(3), d(4), d(5), d(6), d(7))
            : camera::Distortion::plumbBob(d(0), d(1), d(2), d(3), d(4));
  return c;
}

}  // namespace

StereoCalibrationResult calibrateStereo(const CheckerboardSpec& board, int width, int height,
                                        std::span<const StereoView> views,
                                        const StereoCalibrationOptions& options) {
  options.validate();
  board.validate();
  StereoCalibrationResult result;
  result.reasons.assign(views.size(), "");
  std::vector<std::size_t> used;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!views[v].left || !views[v].right) {
      result.reasons[v] = !views[v].left && !views[v].right ? "board not found in either image"
                          : !views[v].left                  ? "board not found in the left image"
                                                            : "board not found in the right image";
      continue;
    }
    used.push_back(v);
  }
  const auto requireEnough = [&] {
    if (static_cast<int>(used.size()) < options.min_views)
      throw Error(
          fmt::format("only {} of {} views show the board in both images (at least {} are needed)",
                      used.size(), views.size(), options.min_views));
  };
  requireEnough();

  std::vector<cv::Point3f> model;
  for (const geometry::Vec3& p : boardCorners(board))
    model.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0F);
  const cv::Size size(width, height);
  const int flags = options.rational_model ? cv::CALIB_RATIONAL_MODEL : cv::CALIB_FIX_K3;
  for (int round = 0; round < 3; ++round) {
    std::vector<std::vector<cv::Point3f>> object(used.size(), model);
    std::vector<std::vector<cv::Point2f>> left;
    std::vector<std::vector<cv::Point2f>> right;
    for (const std::size_t v : used) {
      // The two images may read the board from opposite ends: the right's reading is the one
      // whose first-to-last direction agrees with the left's.
      std::vector<geometry::Vec2> r = *views[v].right;
      const geometry::Vec2 dl = views[v].left->back() - views[v].left->front();
      if ((r.back() - r.front()).dot(dl) < 0.0) r = reversedCorners(r);
      left.push_back(points(*views[v].left));
      right.push_back(points(r));
    }
    cv::Mat K1;
    cv::Mat D1;
    cv::Mat K2;
    cv::Mat D2;
    cv::Mat R;
    cv::Mat T;
    cv::Mat E;
    cv::Mat F;
    cv::Mat per_view;
    try {
      std::vector<cv::Mat> rvecs;
      std::vector<cv::Mat> tvecs;
      result.left_rms_px = cv::calibrateCamera(object, left, size, K1, D1, rvecs, tvecs, flags);
      result.right_rms_px = cv::calibrateCamera(object, right, size, K2, D2, rvecs, tvecs, flags);
      result.rms_px = cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, size, R, T, E, F,
                                          per_view, flags | cv::CALIB_USE_INTRINSIC_GUESS);
    } catch (const cv::Exception& e) {
      throw Error(fmt::format("OpenCV's stereo calibration failed: {}", e.what()));
    }
    result.rig.left = cameraFrom(K1, D1, width, height, options.rational_model);
    result.rig.right = cameraFrom(K2, D2, width, height, options.rational_model);
    Eigen::Matrix3d Re;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        Re(r, c) = R.at<double>(r, c);
    result.rig.T_right_left = geometry::Pose::Identity();
    result.rig.T_right_left.linear() = geometry::so3Orthonormalize(Re);
    result.rig.T_right_left.translation() =
        geometry::Vec3(T.at<double>(0), T.at<double>(1), T.at<double>(2));

    std::vector<double> rms;
    for (int i = 0; i < per_view.rows; ++i)
      rms.push_back(std::max(per_view.at<double>(i, 0), per_view.at<double>(i, 1)));
    const detail::ViewRejection rejection =
        detail::rejectViews(rms, options.max_view_rms_px, options.view_rms_factor);
    std::vector<std::size_t> kept;
    for (const std::size_t k : rejection.kept)
      kept.push_back(used[k]);
    for (const auto& [k, reason] : rejection.rejected)
      result.reasons[used[k]] = reason;
    if (kept.size() == used.size()) break;
    used = kept;
    requireEnough();
  }
  result.used = used.size();
  return result;
}

}  // namespace sarpd::calibration

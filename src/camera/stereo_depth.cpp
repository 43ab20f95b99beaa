// Depth from a calibrated stereo pair at a working scale (stereo_depth.hpp).

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>  // before opencv2/core/eigen.hpp, which needs it
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/stereo_depth.hpp>
#include <sarpd/common/error.hpp>

#include "calibration_checks.hpp"
#include "stereo_rectification.hpp"

namespace sarpd::camera {

namespace {

constexpr const char* kOptions = "StereoDepthOptions";
/// The rectified canvas's size over the working size's (alpha = 1 shrinks the centre by about
/// this much for an endoscope's barrel distortion).
constexpr double kRectifiedUpscale = 1.25;

/// Grey at the working size (INTER_AREA: a resample that averages, as a camera's binning does).
cv::Mat greyAt(const cv::Mat& image, const cv::Size& size) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  if (grey.size() == size) return grey;
  cv::Mat scaled;
  cv::resize(grey, scaled, size, 0.0, 0.0, cv::INTER_AREA);
  return scaled;
}

void checkImage(const cv::Mat& image, const cv::Size& size, const char* which) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1) || image.size() != size)
    throw Error(
        fmt::format("StereoDepth: the {} image must be CV_8UC3 or CV_8UC1 of {}x{}, got "
                    "{}x{} of type {}",
                    which, size.width, size.height, image.cols, image.rows, image.type()));
}

}  // namespace

void StereoDepthOptions::validate() const {
  if (!std::isfinite(scale) || scale <= 0.0 || scale > 1.0)
    throw Error::inOptions(kOptions, "scale", fmt::format("must be in (0, 1], got {}", scale));
  if (!std::isfinite(min_depth_m) || min_depth_m <= 0.0)
    throw Error::inOptions(kOptions, "min_depth_m",
                           fmt::format("must be finite and > 0, got {}", min_depth_m));
  if (!std::isfinite(max_depth_m) || max_depth_m <= min_depth_m)
    throw Error::inOptions(
        kOptions, "max_depth_m",
        fmt::format("must be finite and > min_depth_m ({}), got {}", min_depth_m, max_depth_m));
  if (block_size < 1 || block_size > 21 || block_size % 2 == 0)
    throw Error::inOptions(kOptions, "block_size",
                           fmt::format("must be odd, 1 to 21, got {}", block_size));
  if (uniqueness_ratio < 0 || uniqueness_ratio > 100)
    throw Error::inOptions(
        kOptions, "uniqueness_ratio",
        fmt::format("must be a percentage (0 to 100), got {}", uniqueness_ratio));
  if (speckle_window_px < 0)
    throw Error::inOptions(kOptions, "speckle_window_px",
                           fmt::format("must be >= 0, got {}", speckle_window_px));
  if (speckle_range < 1)
    throw Error::inOptions(kOptions, "speckle_range",
                           fmt::format("must be >= 1, got {}", speckle_range));
}

StereoDepth::StereoDepth(const StereoRig& rig, const StereoDepthOptions& options)
    : options_(options) {
  options_.validate();
  rig.validate();
  rig.requireSameImageSize("stereo depth");
  size_full_ = cv::Size(rig.left.width, rig.left.height);
  size_scaled_ =
      cv::Size(std::max(1, static_cast<int>(std::lround(rig.left.width * options_.scale))),
               std::max(1, static_cast<int>(std::lround(rig.left.height * options_.scale))));
  const StereoRig scaled = rig.resampled(size_scaled_.width, size_scaled_.height);
  left_scaled_ = scaled.left;

  // alpha = 1: the rectified images hold every pixel of the distorted ones, corners included
  // (where the tools' shafts often are), on a canvas kRectifiedUpscale times the size so that
  // the centre keeps about its resolution.
  rect_size_ = cv::Size(static_cast<int>(std::lround(size_scaled_.width * kRectifiedUpscale)),
                        static_cast<int>(std::lround(size_scaled_.height * kRectifiedUpscale)));
  const detail::StereoRectification rect = detail::rectifyStereo(scaled, 1.0, rect_size_);
  const cv::Mat& K1 = rect.K1;
  const cv::Mat& D1 = rect.D1;
  const cv::Mat& K2 = rect.K2;
  const cv::Mat& D2 = rect.D2;
  const cv::Mat& R1 = rect.R1;
  const cv::Mat& R2 = rect.R2;
  const cv::Mat& P1 = rect.P1;
  const cv::Mat& P2 = rect.P2;
  cv::initUndistortRectifyMap(K1, D1, R1, P1, rect_size_, CV_32FC1, map_left_x_, map_left_y_);
  cv::initUndistortRectifyMap(K2, D2, R2, P2, rect_size_, CV_32FC1, map_right_x_, map_right_y_);

  // The inverse of the left map: where each distorted left pixel lies in the rectified image.
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(size_scaled_.area()));
  for (int v = 0; v < size_scaled_.height; ++v)
    for (int u = 0; u < size_scaled_.width; ++u)
      pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> rectified;
  cv::undistortPoints(pixels, rectified, K1, D1, R1, P1,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-6));
  rect_of_left_x_.create(size_scaled_, CV_32FC1);
  rect_of_left_y_.create(size_scaled_, CV_32FC1);
  for (int v = 0; v < size_scaled_.height; ++v)
    for (int u = 0; u < size_scaled_.width; ++u) {
      const cv::Point2f& p = rectified[static_cast<std::size_t>(v * size_scaled_.width + u)];
      rect_of_left_x_.at<float>(v, u) = p.x;
      rect_of_left_y_.at<float>(v, u) = p.y;
    }

  focal_rect_px_ = P1.at<double>(0, 0);
  // P2 = [f 0 cx  -f B; ...] with CALIB_ZERO_DISPARITY.
  baseline_m_ = std::abs(P2.at<double>(0, 3) / P2.at<double>(0, 0));
  R_rect_left_ = cv::Matx33d(R1);
  K_rect_ = cv::Matx33d(P1(cv::Rect(0, 0, 3, 3)));
  const double d_max = focal_rect_px_ * baseline_m_ / options_.min_depth_m;
  const double d_min = focal_rect_px_ * baseline_m_ / options_.max_depth_m;
  min_disparity_ = static_cast<int>(std::floor(d_min));
  num_disparities_ =
      std::max(16, 16 * static_cast<int>(std::ceil((d_max - min_disparity_) / 16.0)));
}

DepthMap StereoDepth::compute(const cv::Mat& left, const cv::Mat& right,
                              const cv::Rect& roi_left_px) const {
  checkImage(left, size_full_, "left");
  checkImage(right, size_full_, "right");
  DepthMap out;
  out.scale = options_.scale;
  out.z_left_m = cv::Mat::zeros(size_scaled_, CV_32FC1);
  // The roi in the working scale's pixels (pixel centres map as (c + 0.5) s - 0.5).
  const double s = options_.scale;
  const int x0 = static_cast<int>(std::floor((roi_left_px.x + 0.5) * s - 0.5));
  const int y0 = static_cast<int>(std::floor((roi_left_px.y + 0.5) * s - 0.5));
  const int x1 = static_cast<int>(std::ceil((roi_left_px.br().x - 0.5) * s - 0.5)) + 1;
  const int y1 = static_cast<int>(std::ceil((roi_left_px.br().y - 0.5) * s - 0.5)) + 1;
  const cv::Rect roi = roi_left_px.empty() ? cv::Rect()
                                           : cv::Rect(x0, y0, x1 - x0, y1 - y0) &
                                                 cv::Rect(cv::Point(0, 0), size_scaled_);
  out.roi = roi;
  if (roi.empty()) return out;

  // The roi's box in the rectified image, grown by a block, and on the left by the disparity
  // range: SGBM has no match for the first min_disparity + num_disparities columns.
  double rx0 = 0.0;
  double rx1 = 0.0;
  double ry0 = 0.0;
  double ry1 = 0.0;
  cv::minMaxLoc(rect_of_left_x_(roi), &rx0, &rx1);
  cv::minMaxLoc(rect_of_left_y_(roi), &ry0, &ry1);
  const int pad = options_.block_size;
  const cv::Rect rect_roi = cv::Rect(cv::Point(static_cast<int>(std::floor(rx0)) - pad -
                                                   min_disparity_ - num_disparities_,
                                               static_cast<int>(std::floor(ry0)) - pad),
                                     cv::Point(static_cast<int>(std::ceil(rx1)) + pad + 1,
                                               static_cast<int>(std::ceil(ry1)) + pad + 1)) &
                            cv::Rect(cv::Point(0, 0), size_scaled_);
  if (rect_roi.width <= min_disparity_ + num_disparities_ || rect_roi.height < pad) return out;

  const cv::Mat grey_left = greyAt(left, size_scaled_);
  const cv::Mat grey_right = greyAt(right, size_scaled_);
  cv::Mat rect_left;
  cv::Mat rect_right;
  // Replicated beyond the images' edges: a constant border would be an edge to match.
  cv::remap(grey_left, rect_left, map_left_x_(rect_roi), map_left_y_(rect_roi), cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
  cv::remap(grey_right, rect_right, map_right_x_(rect_roi), map_right_y_(rect_roi),
            cv::INTER_LINEAR, cv::BORDER_REPLICATE);

  const int b = options_.block_size;
  const cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      min_disparity_, num_disparities_, b, 8 * b * b, 32 * b * b, 1, 31, options_.uniqueness_ratio,
      options_.speckle_window_px, options_.speckle_range, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity16;
  sgbm->compute(rect_left, rect_right, disparity16);

  // z along the left camera's axis of each rectified pixel's point: p_left = R_rect_left^T p_rect.
  cv::Mat z_rect = cv::Mat::zeros(rect_roi.size(), CV_32FC1);
  const double f = focal_rect_px_;
  const double cx = K_rect_(0, 2);
  const double cy = K_rect_(1, 2);
  const double fB = f * baseline_m_;
  // A block that reaches past the left image's edge matches the replicated border: no depth.
  const cv::Mat map_x = map_left_x_(rect_roi);
  const cv::Mat map_y = map_left_y_(rect_roi);
  const auto edge = static_cast<float>(b);
  const auto x_max = static_cast<float>(size_scaled_.width - 1 - b);
  const auto y_max = static_cast<float>(size_scaled_.height - 1 - b);
  const auto inside = [&](int r, int c) {
    const float x = map_x.at<float>(r, c);
    const float y = map_y.at<float>(r, c);
    return x >= edge && y >= edge && x <= x_max && y <= y_max;
  };
  for (int r = 0; r < disparity16.rows; ++r) {
    const auto* d16 = disparity16.ptr<std::int16_t>(r);
    auto* z = z_rect.ptr<float>(r);
    for (int c = 0; c < disparity16.cols; ++c) {
      const double d = d16[c] / 16.0;
      if (d16[c] < min_disparity_ * 16 || d <= 0.0 || !inside(r, c)) continue;
      const double Z = fB / d;
      if (Z < options_.min_depth_m || Z > options_.max_depth_m) continue;
      const double X = (rect_roi.x + c - cx) * Z / f;
      const double Y = (rect_roi.y + r - cy) * Z / f;
      z[c] = static_cast<float>(R_rect_left_(0, 2) * X + R_rect_left_(1, 2) * Y +
                                R_rect_left_(2, 2) * Z);
    }
  }
  // Back to the left image's own pixels (nearest: a depth is never blended across an edge).
  const cv::Mat back_x = rect_of_left_x_(roi) - static_cast<float>(rect_roi.x);
  const cv::Mat back_y = rect_of_left_y_(roi) - static_cast<float>(rect_roi.y);
  cv::Mat z_roi = out.z_left_m(roi);
  cv::remap(z_rect, z_roi, back_x, back_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  out.valid_pixels = static_cast<std::size_t>(cv::countNonZero(z_roi));
  return out;
}

}  // namespace sarpd::camera

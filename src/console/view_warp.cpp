// The predicted view: the delayed pair warped to the predicted camera with its own depth
// (view_warp.hpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/console/view_warp.hpp>

namespace sarpd::console {

namespace {

constexpr const char* kOptions = "ViewWarpOptions";
/// A map entry for "no data": far outside any image, also after the bilinear upsampling mixes
/// it with a neighbour.
constexpr float kNoData = -1e6F;

/// The depth at a grid pixel (bilinear over the known neighbours), or 0.
float sampleDepth(const cv::Mat& z, const geometry::Vec2& uv) {
  const double x = std::floor(uv.x());
  const double y = std::floor(uv.y());
  const double fx = uv.x() - x;
  const double fy = uv.y() - y;
  double sum = 0.0;
  double weight = 0.0;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const int u = static_cast<int>(x) + dx;
      const int v = static_cast<int>(y) + dy;
      if (u < 0 || v < 0 || u >= z.cols || v >= z.rows) continue;
      const float value = z.at<float>(v, u);
      if (!(value > 0.0F)) continue;
      const double w = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
      sum += w * value;
      weight += w;
    }
  return weight > 1e-6 ? static_cast<float>(sum / weight) : 0.0F;
}

ViewWarpOptions validated(ViewWarpOptions options) {
  options.validate();
  return options;
}

}  // namespace

void ViewWarpOptions::validate() const {
  try {
    depth.validate();
  } catch (const Error& e) {
    throw Error::inOptions(kOptions, "depth", e.what());
  }
  if (fill_holes_px < 0)
    throw Error::inOptions(kOptions, "fill_holes_px",
                           fmt::format("must be >= 0, got {}", fill_holes_px));
  if (iterations < 1 || iterations > 20)
    throw Error::inOptions(kOptions, "iterations",
                           fmt::format("must be in [1, 20], got {}", iterations));
  if (neutral_grey < 0 || neutral_grey > 255)
    throw Error::inOptions(kOptions, "neutral_grey",
                           fmt::format("must be in [0, 255], got {}", neutral_grey));
}

std::string_view toString(ViewDepthStatus status) {
  switch (status) {
    case ViewDepthStatus::kMeasured:
      return "measured";
    case ViewDepthStatus::kNoValidPixels:
      return "no valid depth";
    case ViewDepthStatus::kMonoCamera:
      return "mono camera";
  }
  return "?";
}

cv::Mat filledDepth(const camera::DepthMap& depth, int fill_holes_px) {
  const cv::Mat& z = depth.z_left_m;
  cv::Mat known = z > 0.0F;
  if (cv::countNonZero(known) == 0) return cv::Mat::zeros(z.size(), CV_32FC1);
  cv::Mat out = z.clone();
  if (fill_holes_px > 0) {
    // The mean of the known depths around each hole (a normalised box filter).
    cv::Mat weight;
    known.convertTo(weight, CV_32FC1, 1.0 / 255.0);
    cv::Mat sum;
    cv::Mat count;
    const cv::Size box(2 * fill_holes_px + 1, 2 * fill_holes_px + 1);
    cv::boxFilter(z, sum, CV_32F, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    cv::boxFilter(weight, count, CV_32F, box, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    for (int v = 0; v < z.rows; ++v)
      for (int u = 0; u < z.cols; ++u)
        if (!known.at<std::uint8_t>(v, u) && count.at<float>(v, u) > 0.5F)
          out.at<float>(v, u) = sum.at<float>(v, u) / count.at<float>(v, u);
  }
  // What is still unknown takes the median of what was known.
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(cv::countNonZero(known)));
  for (int v = 0; v < z.rows; ++v)
    for (int u = 0; u < z.cols; ++u)
      if (known.at<std::uint8_t>(v, u)) values.push_back(z.at<float>(v, u));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                   values.end());
  const float median = values[values.size() / 2];
  out.setTo(median, out <= 0.0F);
  return out;
}

ViewWarp::ViewWarp(const camera::StereoRig& rig, ViewWarpOptions options)
    : options_(validated(std::move(options))), rig_(rig), depth_(rig, options_.depth) {
  const camera::CameraModel& grid_camera = depth_.leftAtScale();
  grid_ = cv::Size(grid_camera.width, grid_camera.height);
  const double sx = static_cast<double>(grid_.width) / rig.left.width;
  const double sy = static_cast<double>(grid_.height) / rig.left.height;
  for (int eye = 0; eye < 2; ++eye) {
    EyeGrid& g = eyes_[static_cast<std::size_t>(eye)];
    g.full = eye == 0 ? rig.left : rig.right;
    g.rays.resize(static_cast<std::size_t>(grid_.area()));
    for (int v = 0; v < grid_.height; ++v)
      for (int u = 0; u < grid_.width; ++u) {
        // The grid pixel's centre in the full image (as cv::resize places them).
        const geometry::Vec2 uv((u + 0.5) / sx - 0.5, (v + 0.5) / sy - 0.5);
        const std::optional<geometry::Vec2> xy = camera::undistortToNormalized(g.full, uv);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        g.rays[static_cast<std::size_t>(v * grid_.width + u)] =
            xy ? geometry::Vec3(xy->x(), xy->y(), 1.0) : geometry::Vec3(nan, nan, nan);
      }
  }
}

void ViewWarp::eyeMap(int eye, const cv::Mat& z_src, const geometry::Pose& T_src_tgt,
                      cv::Mat& map_x, cv::Mat& map_y, double& no_data_share) const {
  const EyeGrid& g = eyes_[static_cast<std::size_t>(eye)];
  const camera::CameraModel& grid_camera = depth_.leftAtScale();
  // The predicted eye's frame in the delayed left camera's, and the delayed eye's from it.
  const geometry::Pose T_left_eye =
      eye == 0 ? geometry::Pose::Identity() : rig_.T_right_left.inverse();
  const geometry::Pose T_srcleft_tgteye = T_src_tgt * T_left_eye;
  const geometry::Pose T_srceye_srcleft = eye == 0 ? geometry::Pose::Identity() : rig_.T_right_left;
  const geometry::Vec3 A = T_srcleft_tgteye.translation();
  const double median = cv::mean(z_src)[0];
  cv::Mat grid_x(grid_, CV_32FC1, cv::Scalar(kNoData));
  cv::Mat grid_y(grid_, CV_32FC1, cv::Scalar(kNoData));
  std::size_t no_data = 0;
  for (int v = 0; v < grid_.height; ++v)
    for (int u = 0; u < grid_.width; ++u) {
      const geometry::Vec3& ray = g.rays[static_cast<std::size_t>(v * grid_.width + u)];
      // The point at lambda along the ray, in the delayed left camera: A + B lambda.
      const geometry::Vec3 B = T_srcleft_tgteye.linear() * ray;
      bool found = ray.allFinite() && std::abs(B.z()) > 1e-9;
      double lambda = found ? (median - A.z()) / B.z() : 0.0;
      for (int i = 0; found && i < options_.iterations; ++i) {
        const std::optional<geometry::Vec2> uv = camera::project(grid_camera, A + B * lambda);
        const float z = uv ? sampleDepth(z_src, *uv) : 0.0F;
        found = z > 0.0F;
        if (found) lambda = (z - A.z()) / B.z();
        found = found && lambda > 0.0;
      }
      std::optional<geometry::Vec2> uv_src;
      if (found) uv_src = camera::project(g.full, T_srceye_srcleft * (A + B * lambda));
      if (uv_src && uv_src->x() >= -0.5 && uv_src->y() >= -0.5 &&
          uv_src->x() <= g.full.width - 0.5 && uv_src->y() <= g.full.height - 0.5) {
        grid_x.at<float>(v, u) = static_cast<float>(uv_src->x());
        grid_y.at<float>(v, u) = static_cast<float>(uv_src->y());
      } else {
        ++no_data;
      }
    }
  no_data_share = static_cast<double>(no_data) / static_cast<double>(grid_.area());
  const cv::Size full(g.full.width, g.full.height);
  cv::resize(grid_x, map_x, full, 0, 0, cv::INTER_LINEAR);
  cv::resize(grid_y, map_y, full, 0, 0, cv::INTER_LINEAR);
}

WarpedView ViewWarp::warp(const cv::Mat& left, const cv::Mat& right,
                          const geometry::Pose& T_tgt_src, double plane_depth_m) const {
  const cv::Size full(rig_.left.width, rig_.left.height);
  if (left.size() != full || (!right.empty() && right.size() != full))
    throw Error(fmt::format("ViewWarp: images are {}x{} and {}x{}, the calibration's are {}x{}",
                            left.cols, left.rows, right.cols, right.rows, full.width, full.height));
  if (!(std::isfinite(plane_depth_m) && plane_depth_m > 0.0))
    throw Error(fmt::format("ViewWarp: the plane's depth must be > 0, got {}", plane_depth_m));
  if (!T_tgt_src.matrix().allFinite()) throw Error("ViewWarp: the camera's motion is not finite");
  WarpedView out;
  cv::Mat z_src;
  if (right.empty()) {
    out.depth = ViewDepthStatus::kMonoCamera;
  } else {
    const camera::DepthMap depth = depth_.compute(left, right, cv::Rect(cv::Point(0, 0), full));
    out.valid_depth_share =
        static_cast<double>(depth.valid_pixels) / static_cast<double>(grid_.area());
    if (depth.valid_pixels == 0)
      out.depth = ViewDepthStatus::kNoValidPixels;
    else
      z_src = filledDepth(depth, options_.fill_holes_px);
  }
  if (z_src.empty()) z_src = cv::Mat(grid_, CV_32FC1, cv::Scalar(plane_depth_m));

  const geometry::Pose T_src_tgt = T_tgt_src.inverse();
  const cv::Scalar neutral = cv::Scalar::all(options_.neutral_grey);
  for (int eye = 0; eye < (right.empty() ? 1 : 2); ++eye) {
    cv::Mat map_x;
    cv::Mat map_y;
    double no_data = 0.0;
    eyeMap(eye, z_src, T_src_tgt, map_x, map_y, no_data);
    cv::remap(eye == 0 ? left : right, eye == 0 ? out.left : out.right, map_x, map_y,
              cv::INTER_LINEAR, cv::BORDER_CONSTANT, neutral);
    if (eye == 0) out.no_data_share = no_data;
  }
  return out;
}

}  // namespace sarpd::console

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/error.hpp>

#include "distortion_core.hpp"

namespace sarpd::camera {

namespace {

// Value both maps hold where a pixel does not undistort; cv::remap then samples the border.
constexpr float kInvalid = -1.0f;

void validateCanvas(const PinholeCanvas& canvas) {
  if (canvas.width <= 0 || canvas.height <= 0)
    throw Error::inOptions("PinholeCanvas", canvas.width <= 0 ? "width" : "height",
                           fmt::format("must be positive, got {}x{}", canvas.width, canvas.height));
  const auto focal = [](std::string_view name, double f) {
    if (!std::isfinite(f) || f <= 0.0)
      throw Error::inOptions("PinholeCanvas", name,
                             fmt::format("must be finite and positive, got {}", f));
  };
  focal("K.fx", canvas.K.fx);
  focal("K.fy", canvas.K.fy);
  if (!std::isfinite(canvas.K.cx) || !std::isfinite(canvas.K.cy))
    throw Error::inOptions("PinholeCanvas", "K.cx", "principal point must be finite");
}

}  // namespace

PinholeCanvas pinholeCanvasCovering(const CameraModel& camera, int margin_px) {
  camera.validate();
  if (margin_px < 0)
    throw Error(fmt::format("pinholeCanvasCovering: margin_px must be >= 0, got {}", margin_px));

  double min_x = std::numeric_limits<double>::infinity();
  double max_x = -min_x;
  double min_y = min_x;
  double max_y = -min_x;
  const auto include = [&](int u, int v) {
    const std::optional<Vec2> xy =
        undistortToNormalized(camera, Vec2(static_cast<double>(u), static_cast<double>(v)));
    if (!xy)
      throw Error::inOptions(
          "CameraModel", "D",
          fmt::format("the distortion cannot be inverted at image pixel ({}, {}): the lens model "
                      "folds over inside the {}x{} image",
                      u, v, camera.width, camera.height));
    min_x = std::min(min_x, xy->x());
    max_x = std::max(max_x, xy->x());
    min_y = std::min(min_y, xy->y());
    max_y = std::max(max_y, xy->y());
  };
  for (int u = 0; u < camera.width; ++u) {
    include(u, 0);
    include(u, camera.height - 1);
  }
  for (int v = 0; v < camera.height; ++v) {
    include(0, v);
    include(camera.width - 1, v);
  }

  // Canvas pixel u = fx x + cx must lie in [margin, size - 1 - margin] for x in [min_x, max_x];
  // the slack left by rounding the size up is split evenly between both sides.
  const double margin = static_cast<double>(margin_px);
  const auto fit = [margin](double f, double lo, double hi, int& size, double& c) {
    const double span = f * (hi - lo) + 2.0 * margin;
    size = static_cast<int>(std::ceil(span - 1e-9)) + 1;
    const double slack = static_cast<double>(size - 1) - span;
    c = margin - f * lo + 0.5 * slack;
  };
  PinholeCanvas canvas;
  canvas.K.fx = camera.K.fx;
  canvas.K.fy = camera.K.fy;
  fit(camera.K.fx, min_x, max_x, canvas.width, canvas.K.cx);
  fit(camera.K.fy, min_y, max_y, canvas.height, canvas.K.cy);
  return canvas;
}

DistortionMaps computeDistortionMaps(const CameraModel& camera, const PinholeCanvas& canvas) {
  camera.validate();
  validateCanvas(canvas);
  DistortionMaps maps;
  maps.canvas = canvas;
  maps.map_x.create(camera.height, camera.width, CV_32FC1);
  maps.map_y.create(camera.height, camera.width, CV_32FC1);

  // Plain doubles in the per-pixel loop (undistortCore): no Eigen temporaries.
  const Intrinsics& K = camera.K;
  const Intrinsics& Kc = canvas.K;
  cv::parallel_for_(cv::Range(0, camera.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      auto* row_x = maps.map_x.ptr<float>(v);
      auto* row_y = maps.map_y.ptr<float>(v);
      const double ty = (static_cast<double>(v) - K.cy) / K.fy;
      // Seeds: the answers of the two pixels to the left, extrapolated linearly, are within
      // ~1e-6 of this one, so Newton needs one or two steps.
      int known = 0;  // how many of the previous two pixels have an answer
      double x1 = 0.0, y1 = 0.0, x2 = 0.0, y2 = 0.0;  // answers at u - 1 and u - 2
      for (int u = 0; u < camera.width; ++u) {
        const double tx = (static_cast<double>(u) - K.cx) / K.fx;
        double x = known == 0 ? tx : (known == 1 ? x1 : 2.0 * x1 - x2);
        double y = known == 0 ? ty : (known == 1 ? y1 : 2.0 * y1 - y2);
        bool ok = detail::undistortCore(camera.D, tx, ty, x, y);
        if (!ok && known > 0) {
          x = tx;
          y = ty;
          ok = detail::undistortCore(camera.D, tx, ty, x, y);
        }
        if (ok) {
          x2 = x1;
          y2 = y1;
          x1 = x;
          y1 = y;
          known = known == 0 ? 1 : 2;
          row_x[u] = static_cast<float>(Kc.fx * x + Kc.cx);
          row_y[u] = static_cast<float>(Kc.fy * y + Kc.cy);
        } else {
          known = 0;
          row_x[u] = kInvalid;
          row_y[u] = kInvalid;
        }
      }
    }
  });
  return maps;
}

cv::Mat applyDistortionMaps(const cv::Mat& pinhole_image, const DistortionMaps& maps,
                            int interpolation, const cv::Scalar& border) {
  if (pinhole_image.cols != maps.canvas.width || pinhole_image.rows != maps.canvas.height)
    throw Error(fmt::format("applyDistortionMaps: the pinhole image is {}x{}, the canvas {}x{}",
                            pinhole_image.cols, pinhole_image.rows, maps.canvas.width,
                            maps.canvas.height));
  cv::Mat distorted;
  cv::remap(pinhole_image, distorted, maps.map_x, maps.map_y, interpolation, cv::BORDER_CONSTANT,
            border);
  return distorted;
}

}  // namespace sarpd::camera

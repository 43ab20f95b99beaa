#pragma once

// Distortion maps for rendering (paper §II-B). The renderer draws the tools with an ideal
// pinhole camera (the "canvas") and must then distort them like the endoscope image. For each
// pixel of the distorted image, the maps give the canvas pixel that lands there: the undistort
// mapping of that pixel, expressed in the canvas' pixels. Sampling the pinhole render at the map
// (cv::remap here, a fragment shader in the renderer) gives the distorted render.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/camera_model.hpp>

namespace sarpd::camera {

/// The ideal pinhole camera the tools are rendered with.
struct PinholeCanvas {
  int width = 0;
  int height = 0;
  Intrinsics K;
};

/// A canvas with the camera's focal lengths, whose size and principal point are chosen so that
/// every border pixel of the distorted image (and so, the distortion being one-to-one over the
/// image, the whole image) undistorts at least margin_px inside the canvas (centre-to-centre):
/// barrel distortion needs a larger canvas than the image, pincushion a smaller one.
/// Throws sarpd::Error when margin_px < 0, the camera is invalid, or some border pixel does not
/// undistort (the lens model folds over inside the image).
[[nodiscard]] PinholeCanvas pinholeCanvasCovering(const CameraModel& camera, int margin_px = 2);

struct DistortionMaps {
  /// CV_32FC1, the distorted image's size: canvas pixel (x, y) to sample for each image pixel;
  /// both -1 where undistortion fails.
  cv::Mat map_x;
  cv::Mat map_y;
  PinholeCanvas canvas;
};

/// The maps, computed exactly (Newton, undistortNormalized) in parallel over rows, each pixel
/// seeded with its left neighbour's answer. Throws sarpd::Error for an invalid camera or canvas.
[[nodiscard]] DistortionMaps computeDistortionMaps(const CameraModel& camera,
                                                   const PinholeCanvas& canvas);

/// Distorts a pinhole render (canvas-sized) into the camera's image with cv::remap; pixels the
/// maps mark invalid, or that fall outside the canvas, get `border`. Throws sarpd::Error when the
/// image is not canvas-sized.
[[nodiscard]] cv::Mat applyDistortionMaps(const cv::Mat& pinhole_image, const DistortionMaps& maps,
                                          int interpolation = cv::INTER_LINEAR,
                                          const cv::Scalar& border = cv::Scalar());

}  // namespace sarpd::camera

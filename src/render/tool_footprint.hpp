#pragma once

// Where the tools are, as rectangles (internal to the render module): each part's bounding box,
// in slices, projected into the pinhole canvas; the display pixels that sample those canvas
// rectangles through the distortion map (a block table of the map's bounds). Both distortion
// methods confine their work to these rectangles: the map composite draws and clears only there;
// the vertex warp draws only there, and clears its depth and stencil once every 16 frames
// (vertex_warp_pass.cpp).

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::render::detail {

/// Half-open pixel rectangle [x0, x1) x [y0, y1), rows top-down.
struct Rect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
  [[nodiscard]] long long area() const {
    return empty() ? 0 : static_cast<long long>(x1 - x0) * (y1 - y0);
  }
};

[[nodiscard]] Rect unite(const Rect& a, const Rect& b);
[[nodiscard]] bool intersects(const Rect& a, const Rect& b);
[[nodiscard]] Rect clip(const Rect& r, int width, int height);
[[nodiscard]] Rect intersection(const Rect& a, const Rect& b);

/// Canvas pixels sampled by each block of display pixels: min/max of the map over the block.
struct BlockTable {
  int block = 16;
  int blocks_x = 0;
  int blocks_y = 0;
  std::vector<Eigen::Vector4f> bounds;  // x_min, y_min, x_max, y_max; x_min > x_max: no pixel
  /// The same over groups of kGroup x kGroup blocks, so that a query skips most blocks at once
  /// (a 1080p map has 32 400 blocks of 8 px; a frame asks about some 40 rectangles).
  static constexpr int kGroup = 8;
  int groups_x = 0;
  int groups_y = 0;
  std::vector<Eigen::Vector4f> group_bounds;

  /// Display pixels whose map lands within the canvas rectangle (bilinear footprint included).
  [[nodiscard]] Rect displayRectSampling(const Rect& canvas, int width, int height) const;
};

[[nodiscard]] BlockTable makeBlockTable(const cv::Mat& map_x, const cv::Mat& map_y, int block);

/// Canvas rectangles covering one part (its link-frame bounds lo..hi) in one eye. The box is cut
/// into slices along its longest side (a shaft is 40 times longer than wide), so that a tool
/// crossing the image diagonally gets a staircase of small rectangles rather than one that covers
/// the image. A slice crossing the near plane gives the whole canvas.
void partCanvasRects(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                     const geometry::Pose& T_eye_link, const camera::PinholeCanvas& canvas,
                     double near_m, int margin, std::vector<Rect>& rects);

/// Merges rectangles whose bounding rectangle adds at most 15 % to the pixels they cover.
void mergeRects(std::vector<Rect>& rects);
/// Disjoint rectangles covering the union of `rects`.
[[nodiscard]] std::vector<Rect> disjoint(const std::vector<Rect>& rects);
/// The same field of view at `scale` times the resolution.
[[nodiscard]] camera::PinholeCanvas scaledCanvas(const camera::PinholeCanvas& canvas, double scale);

}  // namespace sarpd::render::detail

#pragma once

// The predicted view (issue 31, beyond the paper): while the endoscope moves, the delayed images
// were taken from where the camera was, but the commands in flight will put it elsewhere. The
// delayed pair is warped to the predicted camera with the depth the pair itself gives
// (camera::StereoDepth over the whole left image, at a coarse scale): for each pixel of the
// predicted camera's eyes, the point it sees is found on the delayed left camera's depth (a
// fixed-point iteration along its ray), and the delayed eye's pixel that saw that point is
// sampled. What the delayed cameras did not see is a neutral fill, and its share is said.
//
// Holes in the depth take the depth of what surrounds them; a pair with no depth at all (a
// textureless view, or no right image) is warped on a fronto-parallel plane at a depth the
// caller gives, and says so.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_depth.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::console {

struct ViewWarpOptions {
  /// The depth of the whole view: coarser than the tissue's (the warp needs the scene's shape,
  /// not the tools' edges), so that it keeps the display's rate.
  camera::StereoDepthOptions depth{.scale = 0.25};
  /// Holes in the depth up to this far (pixels at the depth's scale) take the mean depth around
  /// them; the rest takes the median of the view.
  int fill_holes_px = 8;
  /// Steps of the fixed-point search along each ray (each one samples the depth once).
  int iterations = 4;
  /// Grey level of what the delayed cameras did not see.
  int neutral_grey = 128;

  /// Throws sarpd::Error::inOptions("ViewWarpOptions", field, ...).
  void validate() const;
};

enum class ViewDepthStatus {
  kMeasured,       ///< the pair's depth, holes filled
  kNoValidPixels,  ///< the pair gave no depth: warped on the caller's plane
  kMonoCamera,     ///< no right image: warped on the caller's plane
};
inline constexpr std::size_t kViewDepthStatusCount = 3;
[[nodiscard]] std::string_view toString(ViewDepthStatus status);

struct WarpedView {
  cv::Mat left;   ///< the delayed left image as the predicted left camera would see it
  cv::Mat right;  ///< the same for the right eye; empty when the input's was
  ViewDepthStatus depth = ViewDepthStatus::kMeasured;
  /// Of the predicted left eye's pixels, the share the delayed cameras did not see (neutral).
  double no_data_share = 0.0;
  double valid_depth_share = 0.0;  ///< of the delayed left view, the pixels with a depth
};

class ViewWarp {
 public:
  /// The rig the images come from (the console's calibration). Throws sarpd::Error for bad
  /// options (naming the field) or a rig without a right camera's size.
  explicit ViewWarp(const camera::StereoRig& rig, ViewWarpOptions options = {});

  /// The delayed pair (the rig's size; CV_8UC3 or CV_8UC1; `right` may be empty) warped by
  /// T_tgt_src: the predicted left camera from the delayed one. `plane_depth_m` (> 0) is the
  /// depth to warp on when the pair gives none. sarpd::Error for images of another size.
  [[nodiscard]] WarpedView warp(const cv::Mat& left, const cv::Mat& right,
                                const geometry::Pose& T_tgt_src, double plane_depth_m) const;

  [[nodiscard]] const ViewWarpOptions& options() const { return options_; }

 private:
  /// Per eye, the pixels of the grid where the eye's map is computed to the full image's.
  struct EyeGrid {
    camera::CameraModel full;          ///< the eye's camera at the images' size
    std::vector<geometry::Vec3> rays;  ///< per grid pixel, its ray (z = 1), or NaN
  };

  /// The eye's map from the predicted eye's pixels to the delayed eye's (full-size maps),
  /// marking the grid pixels with no data; `z_src` the delayed left view's filled depth.
  void eyeMap(int eye, const cv::Mat& z_src, const geometry::Pose& T_src_tgt, cv::Mat& map_x,
              cv::Mat& map_y, double& no_data_share) const;

  ViewWarpOptions options_;
  camera::StereoRig rig_;
  camera::StereoDepth depth_;
  cv::Size grid_;
  std::array<EyeGrid, 2> eyes_;
};

/// The depth map's holes filled (ViewWarpOptions::fill_holes_px, then the median of what is
/// known): CV_32FC1 at the map's size, 0 only where nothing at all is known.
[[nodiscard]] cv::Mat filledDepth(const camera::DepthMap& depth, int fill_holes_px);

}  // namespace sarpd::console

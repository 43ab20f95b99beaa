#pragma once

// Depth from a calibrated stereo pair (issue 31: what lies in front of the predicted tools), on the
// console's side: both images resampled to a working scale, rectified (cv::stereoRectify), matched
// by OpenCV's semi-global block matcher (cv::StereoSGBM) inside a region of interest only, and the
// depth mapped back to the left image's own (distorted) pixels, so that whoever asks "what is in
// front of this point" projects with the left camera's lens model and looks it up.
//
// docs/tissue.md has the parameters' reasons and the measured cost.

#include <cstddef>

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::camera {

struct StereoDepthOptions {
  /// The resolution depth is computed at, relative to the images: 0.5 matches a quarter of the
  /// pixels (SGBM's cost grows with pixels times disparities).
  double scale = 0.5;
  /// The depths searched (m): they set the disparity range. An endoscope sees tissue from a few
  /// centimetres to a few decimetres.
  double min_depth_m = 0.04;
  double max_depth_m = 0.25;
  int block_size = 5;           ///< SGBM's matched block, odd, pixels at the working scale
  int uniqueness_ratio = 15;    ///< percent by which the best match must win
  int speckle_window_px = 100;  ///< disparity blobs smaller than this are dropped (0: keep all)
  int speckle_range = 2;        ///< disparity step (pixels) inside one blob

  /// Throws sarpd::Error::inOptions("StereoDepthOptions", field, ...).
  void validate() const;
};

/// Depth seen by the left camera, at the working scale.
struct DepthMap {
  /// CV_32FC1, the left image resampled to the working scale: z (m, along the left camera's
  /// axis) of what the left camera sees at that pixel; 0 where it is not known (outside the
  /// region asked for, no match, or an ambiguous one). Pixel (u, v) is the image's pixel
  /// ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5).
  cv::Mat z_left_m;
  double scale = 1.0;
  cv::Rect roi;                  ///< where it was computed, in z_left_m's pixels
  std::size_t valid_pixels = 0;  ///< pixels with a depth inside roi
};

class StereoDepth {
 public:
  /// Throws sarpd::Error for an invalid rig or options, or a rig whose images differ in size.
  explicit StereoDepth(const StereoRig& rig, const StereoDepthOptions& options = {});

  /// Depth where the left camera's pixels `roi_left_px` (in the images' own pixels) are; the
  /// rest of the map is 0. `left` and `right` are the distorted images as the cameras give them
  /// (CV_8UC3 BGR or CV_8UC1), of the calibration's size: sarpd::Error otherwise. An empty roi,
  /// or one outside the image, gives a map with no valid pixels.
  [[nodiscard]] DepthMap compute(const cv::Mat& left, const cv::Mat& right,
                                 const cv::Rect& roi_left_px) const;

  /// The left camera at the working scale (the map's pixels).
  [[nodiscard]] const CameraModel& leftAtScale() const { return left_scaled_; }
  [[nodiscard]] const StereoDepthOptions& options() const { return options_; }

 private:
  StereoDepthOptions options_;
  CameraModel left_scaled_;
  cv::Size size_scaled_;
  cv::Size size_full_;
  cv::Size rect_size_;                       ///< the rectified images'
  cv::Mat map_left_x_, map_left_y_;          ///< rectified -> distorted left (scaled pixels)
  cv::Mat map_right_x_, map_right_y_;        ///< rectified -> distorted right
  cv::Mat rect_of_left_x_, rect_of_left_y_;  ///< distorted left -> rectified (the inverse)
  double focal_rect_px_ = 0.0;
  double baseline_m_ = 0.0;
  cv::Matx33d R_rect_left_;  ///< p_rect = R_rect_left * p_left
  cv::Matx33d K_rect_;
  int min_disparity_ = 0;
  int num_disparities_ = 16;
};

}  // namespace sarpd::camera

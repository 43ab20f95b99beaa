#pragma once

// What the realistic world's camera does to a rendered stereo pair after its optics
// (endoscope_renderer.hpp): smoke in front of the scene, then the exposure control's gain, then
// JPEG compression, as a camera head with a lossy link sends it (issue 29). Stateful: the
// exposure follows the images' brightness from frame to frame, one gain for both eyes, as one
// camera controller drives both sensors.

#include <cstdint>

#include <opencv2/core.hpp>

#include <sarpd/sim/world_look.hpp>

namespace sarpd::sim {

/// The exposure control's response: each frame the gain moves this fraction of the way (in
/// log) toward the gain that would bring the left image's mean to the target, within its range.
struct ExposureControl {
  double rate = 0.25;
  double min_gain = 0.4;
  double max_gain = 3.0;
};

class CameraElectronics {
 public:
  /// `look`: the world's drawn look (its haze, exposure and JPEG settings; those that are off do
  /// nothing); `seed` draws the smoke's shape. Throws sarpd::Error for an invalid `control`.
  CameraElectronics(const WorldLook& look, std::uint64_t seed, ExposureControl control = {});

  /// Processes one frame's images in place (CV_8UC3; `right` may be empty for a mono camera).
  /// Throws sarpd::Error for another type or mismatched sizes.
  void process(cv::Mat& left, cv::Mat& right, std::uint64_t frame_index);

  /// The gain the last frame was taken with (1 before the first, and without auto-exposure).
  [[nodiscard]] double gain() const { return gain_; }

 private:
  /// The smoke's density over the image (CV_32FC1, 0..haze_density), drifting with the frame.
  [[nodiscard]] cv::Mat hazeDensity(cv::Size size, std::uint64_t frame_index);
  void applyHaze(cv::Mat& image, const cv::Mat& density) const;
  void updateGain(const cv::Mat& left);

  WorldLook look_;
  std::uint64_t seed_;
  ExposureControl control_;
  double gain_ = 1.0;
  cv::Mat haze_a_, haze_b_;  ///< two low-frequency fields the smoke drifts between
};

/// JPEG-compresses and decompresses `image` at `quality` (1..100) in place.
void applyJpeg(cv::Mat& image, int quality);

}  // namespace sarpd::sim

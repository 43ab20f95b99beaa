#pragma once

// Stereo calibration of the endoscope from checkerboard views (docs/architecture.md's front end
// over OpenCV): each camera by cv::calibrateCamera, then both with their relative pose by
// cv::stereoCalibrate, views far off the fit rejected with a reason and the fit rerun. The
// result is a StereoRig, written as ROS camera_info YAMLs (camera::cameraInfosFromStereoRig:
// what ROS camera_calibration writes) and as OpenCV's stereo file.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <sarpd/calibration/checkerboard.hpp>
#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::calibration {

struct StereoCalibrationOptions {
  /// OpenCV's rational model (8 coefficients) instead of plumb_bob with k3 = 0.
  bool rational_model = false;
  /// A view is rejected when its RMS exceeds both of these (pixels; times the median view's).
  double max_view_rms_px = 1.0;
  double view_rms_factor = 3.0;
  int min_views = 5;
  /// Throws sarpd::Error::inOptions("StereoCalibrationOptions", field, ...).
  void validate() const;
};

/// One pair of images: the corners found in each (nullopt: not found).
struct StereoView {
  std::optional<std::vector<geometry::Vec2>> left;
  std::optional<std::vector<geometry::Vec2>> right;
};

struct StereoCalibrationResult {
  camera::StereoRig rig;
  double rms_px = 0.0;  ///< cv::stereoCalibrate's, over both images of the used views
  double left_rms_px = 0.0;
  double right_rms_px = 0.0;
  std::size_t used = 0;
  std::vector<std::string> reasons;  ///< per view: why not used ("" when used)
};

/// Throws sarpd::Error naming the cause when fewer than min_views views have the board in both
/// images, or OpenCV fails.
[[nodiscard]] StereoCalibrationResult calibrateStereo(const CheckerboardSpec& board, int width,
                                                      int height, std::span<const StereoView> views,
                                                      const StereoCalibrationOptions& options = {});

}  // namespace sarpd::calibration

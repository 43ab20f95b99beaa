#pragma once

// A stereo pair drawn without GL for the depth tests (test-only): fronto-parallel textured
// planes seen by a calibrated rig through its lens model, every pixel's ray traced to the nearest
// plane, with the depth each left pixel truly sees.

#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::testing {

/// A plane z = z_m in the left camera, where its points' normalised x (X / Z) is below x_max.
struct FrontoPlane {
  double z_m = 0.1;
  double x_max = std::numeric_limits<double>::infinity();
};

class StereoScene {
 public:
  /// A random texture (seeded), 0.1 mm per texel on every plane.
  explicit StereoScene(camera::StereoRig rig, unsigned seed = 7);

  [[nodiscard]] const camera::StereoRig& rig() const { return rig_; }
  /// Both distorted images (CV_8UC3, grey levels) of the planes, the nearest seen.
  [[nodiscard]] std::pair<cv::Mat, cv::Mat> images(const std::vector<FrontoPlane>& planes) const;
  /// The same from the rig moved to T_cam_scene: the moved left camera from the planes' frame
  /// (the unmoved left camera's).
  [[nodiscard]] std::pair<cv::Mat, cv::Mat> imagesFrom(const std::vector<FrontoPlane>& planes,
                                                       const geometry::Pose& T_cam_scene) const;
  /// The depth the left camera sees at its pixel (u, v); +inf for none.
  [[nodiscard]] double trueDepth(double u, double v, const std::vector<FrontoPlane>& planes) const;

 private:
  [[nodiscard]] cv::Mat view(const camera::CameraModel& camera, const geometry::Pose& T_cam_left,
                             const std::vector<FrontoPlane>& planes) const;
  camera::StereoRig rig_;
  cv::Mat texture_;
};

}  // namespace sarpd::testing

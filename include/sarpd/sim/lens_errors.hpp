#pragma once

// The realistic world's endoscope is not its calibration (issue 29): a stereo calibration leaves
// errors in what it estimates, so the camera that takes the images differs from the rig the
// console reads by about what a real calibration misses. Drawn from the seed, each camera on its
// own: the focal lengths scaled by up to focal_scale_max, k1 shifted by up to k1_max; and the
// baseline lengthened or shortened by up to baseline_max_m.

#include <cstdint>

#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::sim {

struct LensErrorOptions {
  double focal_scale_max = 0.01;   ///< focal length, +-1 %
  double k1_max = 0.02;            ///< the first radial coefficient
  double baseline_max_m = 0.0002;  ///< +-0.2 mm
  /// Throws sarpd::Error::inOptions("LensErrorOptions", field, ...).
  void validate() const;
};

/// The rig the camera has, from the one it was calibrated as (platform-independent draws).
[[nodiscard]] camera::StereoRig trueRig(const camera::StereoRig& calibrated,
                                        const LensErrorOptions& options, std::uint64_t seed);

/// How far the true rig puts a point from where the calibrated one does: the mean, over a grid of
/// points filling the left image at `depth_m`, of the pixel shift in the left and right images.
[[nodiscard]] double meanReprojectionShiftPx(const camera::StereoRig& calibrated,
                                             const camera::StereoRig& truth, double depth_m);

}  // namespace sarpd::sim

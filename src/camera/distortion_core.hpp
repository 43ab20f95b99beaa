#pragma once

// The Newton undistortion on plain doubles, shared by undistortNormalized and the distortion
// maps: the maps call it for every pixel, and Eigen temporaries would dominate in Debug builds.

#include <sarpd/camera/camera_model.hpp>

namespace sarpd::camera::detail {

/// Solves distortNormalized(D, (x, y)) = (tx, ty). (x, y) is the seed on entry (non-finite: start
/// at (tx, ty)) and the answer on return; false under the conditions where undistortNormalized
/// returns nullopt (then x, y are unspecified).
[[nodiscard]] bool undistortCore(const Distortion& D, double tx, double ty, double& x, double& y);

}  // namespace sarpd::camera::detail

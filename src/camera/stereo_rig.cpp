#include <fmt/format.h>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>

#include "validate_camera.hpp"

namespace sarpd::camera {

void StereoRig::validate() const {
  detail::validateCameraModel(left, "StereoRig", "left.");
  detail::validateCameraModel(right, "StereoRig", "right.");
  const Eigen::Matrix4d M = T_right_left.matrix();
  if (!M.allFinite()) throw Error::inOptions("StereoRig", "T_right_left", "has non-finite entries");
  if (!geometry::isRotation(T_right_left.linear(), 1e-6))
    throw Error::inOptions("StereoRig", "T_right_left", "rotation part is not a rotation matrix");
  if (!(baseline() > 0.0))
    throw Error::inOptions("StereoRig", "T_right_left", "baseline is 0 (the two cameras coincide)");
}

void StereoRig::requireSameImageSize(std::string_view needed_for) const {
  if (left.width == right.width && left.height == right.height) return;
  throw Error::inOptions(
      "StereoRig", "right.width",
      fmt::format("the right image is {}x{}, the left {}x{}: {} needs one size", right.width,
                  right.height, left.width, left.height, needed_for));
}

StereoRig StereoRig::resampled(int width, int height) const {
  StereoRig out = *this;
  out.left = camera::resampled(left, width, height);
  out.right = camera::resampled(right, width, height);
  return out;
}

}  // namespace sarpd::camera

#pragma once

// Shared by CameraModel::validate and StereoRig::validate, so a rig names the camera at fault
// ("StereoRig.left.K.fx: ...") with the same checks.

#include <string_view>

#include <sarpd/camera/camera_model.hpp>

namespace sarpd::camera::detail {

/// Throws Error::inOptions(options_type, prefix + field, problem) for the first bad field.
void validateCameraModel(const CameraModel& camera, std::string_view options_type,
                         std::string_view prefix);

}  // namespace sarpd::camera::detail

#pragma once

// ROS camera_info YAML files, as ROS camera_calibration writes left.yaml / right.yaml:
//
//   image_width: 720
//   image_height: 576
//   camera_name: left
//   camera_matrix: {rows: 3, cols: 3, data: [9 numbers, row-major]}
//   distortion_model: plumb_bob            (or rational_polynomial; "none" or "" for none)
//   distortion_coefficients: {rows: 1, cols: N, data: [N numbers]}
//   rectification_matrix: {rows: 3, cols: 3, data: [9 numbers]}
//   projection_matrix: {rows: 3, cols: 4, data: [12 numbers]}

#include <filesystem>

#include <sarpd/camera/camera_info.hpp>

namespace sarpd::camera {

/// Reads and checks a camera_info file. Any problem (missing file, malformed YAML, a missing
/// field, a wrong matrix size, a non-numeric, NaN or infinite value, non-zero skew, a
/// rectification matrix that is not a rotation, an unknown distortion model or a coefficient
/// count it cannot take) throws sarpd::Error with one line naming the file and the field, e.g.
/// "left.yaml: camera_matrix.data: expected 9 numbers, got 8".
[[nodiscard]] CameraInfo readCameraInfoYaml(const std::filesystem::path& path);

/// Writes the camera_calibration layout with every number in its shortest exact decimal form, so
/// readCameraInfoYaml gives back the same doubles. Throws sarpd::Error when the file cannot be
/// written.
void writeCameraInfoYaml(const std::filesystem::path& path, const CameraInfo& info);

}  // namespace sarpd::camera

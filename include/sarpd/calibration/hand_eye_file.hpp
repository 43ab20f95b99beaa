#pragma once

// The hand-eye file sarpd reads (`sarpd demo --handeye FILE`, written by `sarpd calibrate
// handeye`), and the JSON that dVRK's camera registration writes.
//
// handeye.yaml (docs/calibration.md):
//   arm: PSM1
//   T_cam_base: [[r00, r01, r02, tx], [..], [..], [0, 0, 0, 1]]   # metres; base -> left camera
//   ... what the calibration found besides (mounting, square size, RMS), for the record.
//
// T_cam_base maps points of the arm's base frame (dVRK's PSM frame at the remote centre) into
// the left camera's frame, OpenCV's axes (x right, y down, z ahead).

#include <filesystem>
#include <optional>
#include <string>

#include <sarpd/geometry/types.hpp>

namespace sarpd::calibration {

struct HandEyeFile {
  std::string arm;
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  /// What the calibration found besides (written; read back when present).
  std::optional<std::string> board_link;
  std::optional<geometry::Pose> T_link_board;
  std::optional<double> square_m;
  std::optional<double> rms_px;
  std::optional<int> images_used;
};

/// Throws sarpd::Error naming the file and field for a missing file, malformed YAML, a missing
/// arm or T_cam_base, or a T_cam_base that is not a rigid transform.
[[nodiscard]] HandEyeFile readHandEyeYaml(const std::filesystem::path& path);
/// Every number in its shortest exact form; throws sarpd::Error when it cannot be written.
void writeHandEyeYaml(const std::filesystem::path& path, const HandEyeFile& file);

/// dVRK's camera registration output: {"base-frame": {"reference-frame": ..., "transform":
/// 4x4}}. dvrk_axes = false: OpenCV's camera axes (dVRK's "-open-cv" file); true: dVRK's camera
/// axes (x and y turned half a turn about z), the file to copy into the console's configuration.
void writeDvrkRegistrationJson(const std::filesystem::path& path, const geometry::Pose& T_cam_base,
                               const std::string& reference_frame, bool dvrk_axes);

/// The camera axes a registration's transform is in (dvrk_camera_registration writes both files).
enum class RegistrationAxes {
  kOpenCv,  ///< x right, y down, z forward: the "-open-cv" file, sarpd's camera frame
  kDvrk,    ///< x and y turned half a turn about z: the "-dVRK" file
};

/// A dvrk_camera_registration JSON as arm `arm`'s hand-eye: {"base-frame": {"reference-frame":
/// ..., "transform": 4x4}}, or the underscored spellings of dVRK 2.4's system files
/// ("base_frame", "reference_frame"), the transform in metres. Throws sarpd::Error naming the
/// file and the field.
[[nodiscard]] HandEyeFile readDvrkRegistrationJson(
    const std::filesystem::path& path, const std::string& arm,
    RegistrationAxes axes = RegistrationAxes::kOpenCv);

/// A hand-eye of either kind, by its extension: a .json is a dVRK registration of arm `arm`
/// (readDvrkRegistrationJson), anything else sarpd's YAML (readHandEyeYaml, which names its arm).
[[nodiscard]] HandEyeFile readHandEyeFile(const std::filesystem::path& path, const std::string& arm,
                                          RegistrationAxes axes = RegistrationAxes::kOpenCv);

}  // namespace sarpd::calibration

// camera_calibration's left.yaml / right.yaml (ROS camera_info), as `sarpd camera` and the ROS
// console read them: the YAML, the camera model made from it, and the rig from a pair.
// Input: one YAML file, or two as "--- left.yaml" and "--- right.yaml" (fuzz_support.hpp).
#include <optional>

#include <sarpd/camera/camera_info.hpp>
#include <sarpd/camera/camera_info_yaml.hpp>

#include "support/fuzz_support.hpp"

namespace {

std::optional<sarpd::camera::CameraInfo> readInfo(const std::filesystem::path& file) {
  std::optional<sarpd::camera::CameraInfo> info;
  sarpd::fuzz::expectOnlySarpdErrors([&] { info = sarpd::camera::readCameraInfoYaml(file); });
  if (!info) return info;
  // A model made from what the reader accepted is valid, or refused with a sarpd::Error.
  sarpd::fuzz::expectOnlySarpdErrors([&] {
    const sarpd::camera::CameraModel model = sarpd::camera::cameraModelFromInfo(*info);
    model.validate();
  });
  return info;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  const std::string_view input = fz::asText(data, size);
  const auto files = fz::splitFiles(input);
  if (files.size() < 2) {
    (void)readInfo(fz::writeScratchFile("camera.yaml", input));
    return 0;
  }
  const auto left = readInfo(fz::writeScratchFile("left.yaml", files[0].second));
  const auto right = readInfo(fz::writeScratchFile("right.yaml", files[1].second));
  if (left && right)
    fz::expectOnlySarpdErrors([&] {
      const sarpd::camera::StereoRig rig = sarpd::camera::stereoRigFromCameraInfos(*left, *right);
      rig.validate();
    });
  return 0;
}

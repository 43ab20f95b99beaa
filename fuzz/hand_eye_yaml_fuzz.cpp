// The hand-eye file of `sarpd calibrate handeye`, read by `sarpd demo --handeye`, the viewer
// and the ROS console. A pose the reader returns is a rigid transform.
#include <cmath>

#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/geometry/so3.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  const auto file = fz::writeScratchFile("handeye.yaml", fz::asText(data, size));
  fz::expectOnlySarpdErrors([&] {
    const sarpd::calibration::HandEyeFile h = sarpd::calibration::readHandEyeYaml(file);
    fz::check(h.T_cam_base.matrix().allFinite(), "T_cam_base is finite");
    // The reader's own test is isRotation(R, 1e-6); a looser one here cannot disagree with it
    // on rounding.
    fz::check(sarpd::geometry::isRotation(h.T_cam_base.linear(), 1e-5),
              "T_cam_base's rotation is a rotation");
  });
  return 0;
}

// The hand-eye file of `sarpd calibrate handeye`, read by `sarpd demo --handeye`, the viewer
// and the ROS console. A pose the reader returns is a rigid transform.
#include <cmath>

#include <sarpd/calibration/hand_eye_file.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  const auto file = fz::writeScratchFile("handeye.yaml", fz::asText(data, size));
  fz::expectOnlySarpdErrors([&] {
    const sarpd::calibration::HandEyeFile h = sarpd::calibration::readHandEyeYaml(file);
    fz::check(h.T_cam_base.matrix().allFinite(), "T_cam_base is finite");
    const Eigen::Matrix3d R = h.T_cam_base.linear();
    fz::check((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6,
              "T_cam_base's rotation is orthonormal");
    fz::check(std::abs(R.determinant() - 1.0) < 1e-6, "T_cam_base's rotation has det +1");
  });
  return 0;
}

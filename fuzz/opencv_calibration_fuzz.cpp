// The OpenCV stereo calibration file (out_camera_data.xml of the da Vinci tool-tracking data,
// or its YAML twin), the endoscope's rig of every sarpd command. The first byte picks the
// format (even: XML, odd: YAML), the rest is the file. A rig the reader returns is valid.
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/camera/stereo_rig.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  if (size == 0) return 0;
  const char* name = (data[0] % 2 == 0) ? "calibration.xml" : "calibration.yaml";
  const auto file = fz::writeScratchFile(name, fz::asText(data + 1, size - 1));
  fz::expectOnlySarpdErrors([&] {
    const sarpd::camera::StereoRig rig = sarpd::camera::readOpenCvStereoCalibration(file, 1e-3);
    try {
      rig.validate();
    } catch (const sarpd::Error& e) {
      fz::failBug(std::string("the reader returned a rig that is not valid: ") + e.what());
    }
  });
  return 0;
}

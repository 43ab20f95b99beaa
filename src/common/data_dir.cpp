#include <sarpd/common/data_dir.hpp>

namespace sarpd {

std::filesystem::path shippedDataDir() {
  return SARPD_DATA_DIR;
}

std::string davinciCalibrationFile() {
  return (shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml").string();
}

}  // namespace sarpd

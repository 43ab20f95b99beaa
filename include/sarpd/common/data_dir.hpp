#pragma once
// Where the data shipped with sarpd lies: the data/ folder of the source tree it was built from
// (the recorded da Vinci calibration, the default of every --calibration; dVRK's JSON files; the
// meshes). One translation unit (src/common/data_dir.cpp) holds the path, so that no other
// object depends on where the tree lies and CI's clean clones reuse them from ccache
// (docs/hardening.md).
#include <filesystem>
#include <string>

namespace sarpd {

/// The source tree's data/ folder.
[[nodiscard]] std::filesystem::path shippedDataDir();

/// data/davinci-tooltrack/out_camera_data.xml: the recorded da Vinci stereo calibration (T in mm).
[[nodiscard]] std::string davinciCalibrationFile();

}  // namespace sarpd

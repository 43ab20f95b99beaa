#pragma once
// Where the data shipped with sarpd lies (the recorded da Vinci calibration, the default of every
// --calibration; dVRK's JSON files; the meshes): for an installed program (cmake --install, the
// Debian package), <prefix>/share/sarpd/data, found from the program's own path; otherwise the
// data/ folder of the source tree it was built from. One translation unit
// (src/common/data_dir.cpp) holds the source path, so that no other object depends on where the
// tree lies and CI's clean clones reuse them from ccache (docs/hardening.md).
#include <filesystem>
#include <string>

namespace sarpd {

/// The installed data folder of the running program (see installedDataDirOf), or else the source
/// tree's data/ folder.
[[nodiscard]] std::filesystem::path shippedDataDir();

/// `<prefix>/share/sarpd/data` for the first folder `<prefix>` above `program` (up to six levels)
/// that holds one with the da Vinci calibration in it; empty when there is none.
[[nodiscard]] std::filesystem::path installedDataDirOf(const std::filesystem::path& program);

/// data/davinci-tooltrack/out_camera_data.xml: the recorded da Vinci stereo calibration (T in mm).
[[nodiscard]] std::string davinciCalibrationFile();

}  // namespace sarpd

#include <system_error>

#include <sarpd/common/data_dir.hpp>

namespace sarpd {

namespace fs = std::filesystem;

namespace {

// How many folders above the program's own an installed data folder is looked for: bin/sarpd is
// one below the prefix, the ROS nodes (share/sarpd/ros/sarpd/bin) five.
constexpr int kInstallSearchDepth = 6;

}  // namespace

std::filesystem::path installedDataDirOf(const std::filesystem::path& program) {
  std::error_code ec;
  fs::path dir = program.parent_path();
  for (int i = 0; i < kInstallSearchDepth && !dir.empty(); ++i) {
    const fs::path candidate = dir / "share" / "sarpd" / "data";
    if (fs::is_regular_file(candidate / "davinci-tooltrack" / "out_camera_data.xml", ec))
      return candidate;
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  return {};
}

std::filesystem::path shippedDataDir() {
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = installedDataDirOf(program);
    if (!installed.empty()) return installed;
  }
  return SARPD_DATA_DIR;
}

std::string davinciCalibrationFile() {
  return (shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml").string();
}

}  // namespace sarpd

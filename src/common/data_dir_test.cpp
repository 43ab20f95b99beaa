#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd {
namespace {

namespace fs = std::filesystem;

// An installed tree: <prefix>/share/sarpd/data with the da Vinci calibration in it.
fs::path makeInstalledData(const fs::path& prefix) {
  const fs::path data = prefix / "share" / "sarpd" / "data";
  fs::create_directories(data / "davinci-tooltrack");
  std::ofstream(data / "davinci-tooltrack" / "out_camera_data.xml") << "<opencv_storage/>\n";
  return data;
}

TEST(InstalledDataDirOf, FindsTheDataBesideAnInstalledProgram) {
  const fs::path prefix = sarpd::testing::testDirectory() / "inst";
  const fs::path data = makeInstalledData(prefix);
  EXPECT_EQ(installedDataDirOf(prefix / "bin" / "sarpd"), data);
  // The ROS nodes lie deeper, in the ROS package of share/sarpd/ros.
  EXPECT_EQ(installedDataDirOf(prefix / "share" / "sarpd" / "ros" / "sarpd" / "bin" / "sarpd_sim"),
            data);
}

TEST(InstalledDataDirOf, IsEmptyForAProgramOutsideAnInstalledTree) {
  const fs::path root = sarpd::testing::testDirectory();
  EXPECT_TRUE(installedDataDirOf(root / "build" / "release" / "sarpd").empty());
  // A folder of that name without the calibration in it is not an installed tree.
  fs::create_directories(root / "half" / "share" / "sarpd" / "data");
  EXPECT_TRUE(installedDataDirOf(root / "half" / "bin" / "sarpd").empty());
  // Too far above the program to be its prefix.
  const fs::path far = root / "far";
  makeInstalledData(far);
  EXPECT_TRUE(installedDataDirOf(far / "a" / "b" / "c" / "d" / "e" / "f" / "g" / "sarpd").empty());
}

TEST(ShippedDataDir, InTheBuildTreeIsTheSourceTreesData) {
  // The test programs run from the build tree, which is not an installed one.
  EXPECT_TRUE(fs::is_regular_file(shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml"));
  EXPECT_EQ(shippedDataDir().filename(), "data");
  EXPECT_EQ(davinciCalibrationFile(),
            (shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml").string());
}

}  // namespace
}  // namespace sarpd

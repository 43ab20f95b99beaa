// The capture format: round trip, and errors that name the file and the cause.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::calibration {
namespace {

CaptureSet sampleSet(const std::filesystem::path& dir, int images) {
  CaptureSet set;
  set.dir = dir;
  set.mount.board = {8, 5, 0.003};
  set.mount.T_link_board.translation() = geometry::Vec3(0.001, 0.002, -0.02);
  for (int i = 0; i < images; ++i) {
    set.images.push_back({std::filesystem::path("images") / fmt::format("l{}.png", i),
                          std::filesystem::path("images") / fmt::format("r{}.png", i)});
    set.joints.push_back({0.1 * i, -0.2, 0.15, 1.0 / 3.0, 0.0, 0.01});
    set.jaws.push_back(0.2);
  }
  return set;
}

TEST(CaptureSet, WritesAndReadsBackTheSameSet) {
  const auto dir = sarpd::testing::testDirectory();
  const CaptureSet set = sampleSet(dir, 3);
  writeCaptureSet(set);
  const CaptureSet back = readCaptureSet(dir);
  EXPECT_EQ(back.arm_name, "PSM1");
  EXPECT_EQ(back.mount.board.cols, 8);
  EXPECT_EQ(back.mount.link, kinematics::PsmLink::kRoll);
  EXPECT_TRUE(back.mount.T_link_board.isApprox(set.mount.T_link_board, 0.0));
  ASSERT_EQ(back.images.size(), 3U);
  EXPECT_EQ(back.images[1].right, set.images[1].right);
  EXPECT_EQ(back.joints[2], set.joints[2]);  // exact: shortest round-trip text
  EXPECT_EQ(back.jaws[0], 0.2);
}

TEST(CaptureSet, AShortJointFileIsAnErrorNamingBothCounts) {
  const auto dir = sarpd::testing::testDirectory();
  writeCaptureSet(sampleSet(dir, 4));
  std::string joints = sarpd::testing::readText(dir / "joints.csv");
  joints = joints.substr(0, joints.rfind('\n', joints.size() - 2) + 1);  // drop the last row
  sarpd::testing::writeText(dir / "joints.csv", joints);
  const std::string e = sarpd::testing::errorOf([&] { (void)readCaptureSet(dir); });
  EXPECT_NE(e.find("joints.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("3 rows of joints for the 4 images"), std::string::npos) << e;
}

TEST(CaptureSet, MalformedEntriesAreErrorsNamingTheField) {
  const auto dir = sarpd::testing::testDirectory();
  writeCaptureSet(sampleSet(dir, 2));
  const std::string index = sarpd::testing::readText(dir / "captures.json");
  const auto withIndex = [&](const std::string& from, const std::string& to) {
    std::string edited = index;
    const std::size_t at = edited.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    sarpd::testing::writeText(dir / "captures.json", edited);
    return sarpd::testing::errorOf([&] { (void)readCaptureSet(dir); });
  };
  EXPECT_NE(withIndex("\"images/l0.png\"", "\"../l0.png\"").find("images[0].left"),
            std::string::npos);
  EXPECT_NE(withIndex("\"roll\"", "\"elbow\"").find("unknown link 'elbow'"), std::string::npos);
  EXPECT_NE(withIndex("\"cols\": 8", "\"cols\": 5").find("board"), std::string::npos);
  sarpd::testing::writeText(dir / "captures.json", index);
  sarpd::testing::writeText(dir / "joints.csv",
                            "q1,q2,q3,q4,q5,q6,jaw\n0,0,0.1,0,0,0,0\n0,nan,0,0,0,0,0\n");
  EXPECT_NE(sarpd::testing::errorOf([&] { (void)readCaptureSet(dir); }).find("line 3"),
            std::string::npos);
  EXPECT_NE(sarpd::testing::errorOf([&] { (void)readCaptureSet(dir / "missing"); }).find("missing"),
            std::string::npos);
}

TEST(CaptureSet, AnImageLinkLeadingOutOfTheFolderIsRefused) {
  const auto root = sarpd::testing::testDirectory();
  const auto dir = root / "set";
  std::filesystem::create_directories(dir);
  writeCaptureSet(sampleSet(dir, 2));
  // images/ is a link to a folder outside the set: its images are not the set's to read.
  std::filesystem::create_directories(root / "elsewhere");
  std::filesystem::create_directory_symlink(root / "elsewhere", dir / "images");
  const std::string e = sarpd::testing::errorOf([&] { (void)readCaptureSet(dir); });
  EXPECT_NE(e.find("images[0].left: 'images/l0.png' leads outside the folder"), std::string::npos)
      << e;
}

TEST(CaptureSet, TruthRoundTrips) {
  const auto dir = sarpd::testing::testDirectory();
  EXPECT_FALSE(readCaptureTruth(dir).has_value());
  CaptureTruth t;
  t.T_cam_base.translation() = geometry::Vec3(0.09, 0.0, -0.05);
  t.square_m = 0.00302;
  t.corner_noise_px = 0.3;
  t.corners_left_px = {{geometry::Vec2(1.5, 2.25)}, {}};
  writeCaptureTruth(dir, t);
  const std::optional<CaptureTruth> back = readCaptureTruth(dir);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->square_m, 0.00302);
  ASSERT_EQ(back->corners_left_px.size(), 2U);
  EXPECT_EQ(back->corners_left_px[0][0], geometry::Vec2(1.5, 2.25));
  EXPECT_TRUE(back->corners_left_px[1].empty());
}

}  // namespace
}  // namespace sarpd::calibration

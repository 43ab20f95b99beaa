#include <fstream>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/kinematics/tool_track_config.hpp>
#include <sarpd/testing/files.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

namespace fs = std::filesystem;

fs::path trackData(const std::string& name) {
  return sarpd::shippedDataDir() / "davinci-tooltrack" / name;
}

TEST(ToolTrackConfig, ReadsTheRecordedFileLikeTheBuiltins) {
  const std::vector<std::pair<std::string, std::string>> tools = {
      {"lnd_", "LND400006"}, {"pgrasp_", "PGF400093"}, {"mbf_", "MBF400172"}};
  for (const auto& [prefix, tool] : tools) {
    SCOPED_TRACE(prefix);
    const std::vector<ToolKeypoint> read =
        readToolTrackKeypoints(trackData("tool_config.xml"), prefix);
    ASSERT_EQ(read.size(), 16u);
    // Built-in tools carry the two parametric jaw tips first, then the tracker's 16.
    const std::vector<ToolKeypoint>& builtin = builtinTool(tool).geometry.keypoints;
    ASSERT_EQ(builtin.size(), 18u);
    for (std::size_t i = 0; i < 16; ++i) {
      EXPECT_EQ(read[i].name, builtin[i + 2].name);
      EXPECT_EQ(read[i].link, builtin[i + 2].link);
      EXPECT_TRUE(test::vectorsNear(read[i].p_link, builtin[i + 2].p_link, 1e-15)) << read[i].name;
    }
  }
  // A tool the built-ins lack reads too: scissors' tip is 12.84 mm out (mm -> m).
  const std::vector<ToolKeypoint> mcs =
      readToolTrackKeypoints(trackData("tool_config.xml"), "mcs_");
  EXPECT_EQ(mcs.back().name, "tip");
  EXPECT_TRUE(test::vectorsNear(mcs.back().p_link, Vec3(0.0, 0.0, 0.01284), 1e-15));
}

// Reads 4x4 poses (mm) of one sequence of the recorded kinematics with OpenCV.
std::vector<Pose> readPoses(const cv::FileStorage& fs, const std::string& key) {
  std::vector<Pose> out;
  const cv::FileNode seq = fs[key];
  for (auto it = seq.begin(); it != seq.end(); ++it) {
    cv::Mat m;
    (*it) >> m;
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c)
        M(r, c) = m.at<double>(r, c);
    }
    Pose T = Pose::Identity();
    T.linear() = M.topLeftCorner<3, 3>();
    T.translation() = 1e-3 * M.topRightCorner<3, 1>();
    out.push_back(T);
  }
  return out;
}

// The recorded da Vinci kinematics (Ye et al.'s tracker data) gives the end effector pose bHe and
// the wrist frames J4, J5 per frame. Solving our IK for bHe and running our FK must land the
// roll and wrist-pitch frames on J4 and J5 through the fixed rotation of tool_geometry.hpp:
// this checks our DH, the IK on real poses, and the frame mapping of the tracker's keypoints.
TEST(ToolTrackConfig, OurFramesMatchTheRecordedDaVinciWristFrames) {
  ArmDefinition arm = builtinArm("PSM-Classic");
  for (DhJoint& j : arm.joints) {  // the recording's joint ranges are not known: no arm limits
    j.q_min = -std::numeric_limits<double>::infinity();
    j.q_max = std::numeric_limits<double>::infinity();
  }
  const Psm psm(arm, builtinTool("LND400006"));
  Mat3 M;
  M << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  for (const char* file : {"sim-PSM1-2016Feb05T175836.xml", "sim-PSM2-2016Feb05T175836.xml"}) {
    SCOPED_TRACE(file);
    const cv::FileStorage fs(trackData(file).string(), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    const std::vector<Pose> bHe = readPoses(fs, "bHe_poses");
    const std::vector<Pose> J4 = readPoses(fs, "J4_poses");
    const std::vector<Pose> J5 = readPoses(fs, "J5_poses");
    ASSERT_EQ(bHe.size(), 373u);
    ASSERT_EQ(J4.size(), bHe.size());
    ASSERT_EQ(J5.size(), bHe.size());
    PsmJoints seed{};
    double worst_position = 0.0, worst_rotation = 0.0;
    std::size_t exact = 0;
    for (std::size_t f = 0; f < bHe.size(); ++f) {
      const IkResult r = ik(psm, bHe[f], seed);
      ASSERT_EQ(r.status, IkStatus::kOk) << "frame " << f;
      ASSERT_LT(r.position_error_m, 1e-12) << "frame " << f;
      seed = r.q;
      const PsmFk fk = psm.fk(r.q);
      double position = 0.0, rotation = 0.0;
      for (const auto& [ours, theirs] : {std::pair{fk.link(PsmLink::kRoll), J4[f]},
                                         std::pair{fk.link(PsmLink::kWristPitch), J5[f]}}) {
        position = std::max(position, (ours.translation() - theirs.translation()).norm());
        rotation = std::max(
            rotation, geometry::rotationAngle((ours.linear() * M).transpose() * theirs.linear()));
      }
      if (position < 1e-9 && rotation < 1e-9) ++exact;
      worst_position = std::max(worst_position, position);
      worst_rotation = std::max(worst_rotation, rotation);
    }
    // Most frames agree to rounding. A few (9 of PSM1's, 14 of PSM2's 373) do not, by up to
    // 0.25 mm and 0.5 degrees, in the recording itself: there J4/J5 and bHe disagree with any
    // one joint configuration, as if sampled at slightly different times.
    EXPECT_GE(exact, bHe.size() * 95 / 100);
    EXPECT_LT(worst_position, 1e-3) << "metres";
    EXPECT_LT(worst_rotation, 0.02) << "radians";
    std::cout << file << ": " << exact << " of " << bHe.size()
              << " frames agree to 1e-9; worst J4/J5 position " << worst_position << " m, rotation "
              << worst_rotation << " rad\n";
  }
}

class ToolTrackConfigBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sarpd::testing::testDirectory(); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    return sarpd::testing::writeText(dir_ / name, text);
  }
  static void expectError(const fs::path& file, const std::string& prefix, const std::string& field,
                          const std::string& problem) {
    try {
      (void)readToolTrackKeypoints(file, prefix);
      ADD_FAILURE() << "expected sarpd::Error";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
      if (!field.empty()) {
        EXPECT_NE(m.find(": " + field + ": "), std::string::npos) << m;
      }
      EXPECT_NE(m.find(problem), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
    }
  }
  fs::path dir_;
};

TEST_F(ToolTrackConfigBadInput, EachProblemNamesFileAndKey) {
  expectError(dir_ / "absent.xml", "lnd_", "", "cannot open file");
  expectError(trackData("tool_config.xml"), "xyz_", "xyz_shaft_centre", "missing");
  expectError(write("broken.xml",
                    "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1 2\n"
                    "</opencv_storage>\n"),
              "lnd_", "", "malformed OpenCV FileStorage file");
  std::string text = "<?xml version=\"1.0\"?>\n<opencv_storage>\n";
  for (const std::string_view name : toolTrackKeypointNames()) {
    text += "<t_" + std::string(name) + ">" + (name == "logo_s_deep" ? "1. 2." : "1. 2. 3.") +
            "</t_" + std::string(name) + ">\n";
  }
  text += "</opencv_storage>\n";
  expectError(write("short.xml", text), "t_", "t_logo_s_deep", "expected 3 finite numbers");
}

}  // namespace
}  // namespace sarpd::kinematics

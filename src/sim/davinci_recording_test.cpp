#include <cmath>
#include <filesystem>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/davinci_recording.hpp>
#include <sarpd/sim/davinci_replay.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

fs::path data(const char* name) {
  return sarpd::shippedDataDir() / "davinci-tooltrack" / name;
}
const fs::path kPsm1 = data("sim-PSM1-2016Feb05T175836.xml");
const fs::path kPsm2 = data("sim-PSM2-2016Feb05T175836.xml");
const fs::path kHandEye = data("out_handeye_data.xml");

TEST(DavinciRecording, ReadsBothArmsInMetres) {
  for (const auto& [file, key] : {std::pair{kPsm1, "psm1"}, std::pair{kPsm2, "psm2"}}) {
    SCOPED_TRACE(key);
    const DavinciRecording rec = readDavinciRecording(file, kHandEye, key);
    ASSERT_EQ(rec.size(), 373u);
    EXPECT_EQ(rec.T_base_J4.size(), 373u);
    EXPECT_EQ(rec.T_base_J5.size(), 373u);
    ASSERT_EQ(rec.jaw.size(), 373u);
    for (const double j : rec.jaw) {  // README: -0.35 ... 0.84 rad
      EXPECT_GT(j, -0.36);
      EXPECT_LT(j, 0.85);
    }
    // The raw file through OpenCV directly: millimetres, our value times 1000.
    const cv::FileStorage raw(file.string(), cv::FileStorage::READ);
    const cv::Mat bHe0 = raw["bHe_poses"][0].mat();
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(rec.T_base_tip[0].translation()(r) * 1e3, bHe0.at<double>(r, 3), 1e-9);
    const cv::Mat bHc =
        cv::FileStorage(kHandEye.string(), cv::FileStorage::READ)[std::string("bHc_") + key].mat();
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(rec.T_cam_base.inverse().translation()(r) * 1e3, bHc.at<double>(r, 3), 1e-9);
  }
}

// README: inv(bHc_psm1) * bHe[0] puts PSM1's end effector at about (31, 1, 89) mm in the left
// camera, which M1, D1 project to pixel (612, 264); PSM2 lands near (308, 349).
TEST(DavinciRecording, EndEffectorLandsWhereTheReadmeSays) {
  const DavinciRecording psm1 = readDavinciRecording(kPsm1, kHandEye, "psm1");
  const DavinciRecording psm2 = readDavinciRecording(kPsm2, kHandEye, "psm2");
  const geometry::Vec3 p1 = psm1.T_cam_base * psm1.T_base_tip[0].translation();
  EXPECT_NEAR(p1.x(), 0.031, 0.001);
  EXPECT_NEAR(p1.y(), 0.001, 0.001);
  EXPECT_NEAR(p1.z(), 0.089, 0.001);
  const cv::FileStorage cam(data("out_camera_data.xml").string(), cv::FileStorage::READ);
  const cv::Mat M1 = cam["M1"].mat();
  const cv::Mat D1 = cam["D1"].mat();
  for (const auto& [rec, u, v] :
       {std::tuple{&psm1, 612.0, 264.0}, std::tuple{&psm2, 308.0, 349.0}}) {
    const geometry::Vec3 p = 1e3 * (rec->T_cam_base * rec->T_base_tip[0].translation());
    std::vector<cv::Point3d> object{{p.x(), p.y(), p.z()}};
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), M1, D1, image);
    EXPECT_NEAR(image[0].x, u, 2.0) << rec->arm_key;
    EXPECT_NEAR(image[0].y, v, 2.0) << rec->arm_key;
  }
}

class DavinciRecordingBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::testDirectory();
    kinematics_text_ = testing::readText(kPsm1);
    handeye_text_ = testing::readText(kHandEye);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    return testing::writeText(dir_ / name, text);
  }
  fs::path dir_;
  std::string kinematics_text_;
  std::string handeye_text_;
};

TEST_F(DavinciRecordingBadInput, MissingAndMalformedFilesNameTheFile) {
  const fs::path missing = dir_ / "nothing.xml";
  testing::expectFileError([&] { (void)readDavinciRecording(missing, kHandEye, "psm1"); }, missing,
                           "", "no such file");
  testing::expectFileError([&] { (void)readDavinciRecording(kPsm1, missing, "psm1"); }, missing, "",
                           "no such file");
  const fs::path broken = write("broken.xml", kinematics_text_.substr(0, 5000));
  testing::expectFileError([&] { (void)readDavinciRecording(broken, kHandEye, "psm1"); }, broken,
                           "", "malformed");
}

TEST_F(DavinciRecordingBadInput, MissingFieldsWrongSizesAndCountsNameTheField) {
  const std::size_t jaws = kinematics_text_.find("<jaws>");
  const std::size_t jaws_end = kinematics_text_.find("</jaws>") + 7;
  const fs::path no_jaws =
      write("no_jaws.xml", kinematics_text_.substr(0, jaws) + kinematics_text_.substr(jaws_end));
  testing::expectFileError([&] { (void)readDavinciRecording(no_jaws, kHandEye, "psm1"); }, no_jaws,
                           "jaws", "missing");
  const fs::path three_rows =
      write("rows.xml", testing::replaced(kinematics_text_, "<rows>4</rows>", "<rows>3</rows>"));
  testing::expectFileError([&] { (void)readDavinciRecording(three_rows, kHandEye, "psm1"); },
                           three_rows, "J4_poses[0]", "expected a 4x4 matrix, got 3x4");
  const fs::path count = write(
      "count.xml", testing::replaced(kinematics_text_, "<frame_count>373", "<frame_count>374"));
  testing::expectFileError([&] { (void)readDavinciRecording(count, kHandEye, "psm1"); }, count,
                           "bHe_poses", "expected frame_count = 374 entries, got 373");
  const fs::path not_number =
      write("nan.xml", testing::replaced(kinematics_text_, "-3.45962733e-01", "abc"));
  testing::expectFileError([&] { (void)readDavinciRecording(not_number, kHandEye, "psm1"); },
                           not_number, "jaws[0]", "expected a finite number");
  const fs::path no_psm2 = write(
      "handeye.xml", testing::replaced(testing::replaced(handeye_text_, "<bHc_psm2", "<bHc_other"),
                                       "</bHc_psm2", "</bHc_other"));
  testing::expectFileError([&] { (void)readDavinciRecording(kPsm2, no_psm2, "psm2"); }, no_psm2,
                           "bHc_psm2", "missing");
  const fs::path not_rotation = write(
      "rot.xml", testing::replaced(handeye_text_, "-7.9597290074711990e-01", "-1.7959729e+00"));
  testing::expectFileError([&] { (void)readDavinciRecording(kPsm1, not_rotation, "psm1"); },
                           not_rotation, "bHc_psm1.data", "not a rotation");
  testing::expectFileError([&] { (void)readDavinciRecording(kPsm1, kHandEye, "psm3"); }, kHandEye,
                           "bHc_psm3", "unknown arm key");
}

TEST(DavinciReplay, RecordedFramesAreMostlyReachableByTheClassicArm) {
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  for (const auto& [file, key] : {std::pair{kPsm1, "psm1"}, std::pair{kPsm2, "psm2"}}) {
    SCOPED_TRACE(key);
    const DavinciReplay replay =
        replayDavinciRecording(readDavinciRecording(file, kHandEye, key), psm);
    ASSERT_EQ(replay.size(), 373u);
    std::cout
        << key << ": " << replay.reachable << " of " << replay.size()
        << " frames reachable (ik ok) with PSM-Classic + LND400006; worst error of the others "
        << replay.worst_position_error_m * 1e3 << " mm\n";
    EXPECT_GE(replay.reachable, replay.size() * 95 / 100);
    // Independent check of the solutions: FK of the joints reproduces each ok frame's target.
    for (std::size_t f = 0; f < replay.size(); ++f) {
      if (replay.status[f] != kinematics::IkStatus::kOk) continue;
      const Pose T = psm.tipPose(replay.q[f]);
      ASSERT_LT((T.translation() - replay.T_base_tip[f].translation()).norm(), 1e-9) << f;
    }
    // 30 Hz by default: 372 intervals are 12.4 s; frames sit at i / 30 s, halfway is the mean.
    EXPECT_EQ(replay.duration(), teleop::secondsToNs(372.0 / 30.0));
    const TimeNs t10 = teleop::secondsToNs(10.0 / 30.0);
    const TimeNs t10_5 = teleop::secondsToNs(10.5 / 30.0);
    for (std::size_t j = 0; j < 6; ++j) {
      EXPECT_NEAR(replay.jointsAt(t10)[j], replay.q[10][j], 1e-6);
      EXPECT_NEAR(replay.jointsAt(t10_5)[j], 0.5 * (replay.q[10][j] + replay.q[11][j]), 1e-6);
    }
    const geometry::Vec3 mid =
        0.5 * (replay.T_base_tip[10].translation() + replay.T_base_tip[11].translation());
    EXPECT_LT((replay.targetAt(t10_5).translation() - mid).norm(), 1e-9);
    EXPECT_NEAR(replay.jawAt(t10_5), 0.5 * (replay.jaw[10] + replay.jaw[11]), 1e-9);
    EXPECT_EQ(replay.jointsAt(-5), replay.q.front());
    EXPECT_EQ(replay.jointsAt(replay.duration() + 1'000'000'000), replay.q.back());
  }
  DavinciReplayOptions bad;
  bad.frame_rate_hz = 0.0;
  try {
    (void)replayDavinciRecording(readDavinciRecording(kPsm1, kHandEye, "psm1"), psm, bad);
    ADD_FAILURE() << "no error for frame_rate_hz = 0";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DavinciReplayOptions.frame_rate_hz"), std::string::npos);
  }
}

}  // namespace
}  // namespace sarpd::sim

// The simulated hand-eye capture set through the whole calibration: images drawn, corners found,
// eq. 10 solved; issue 7's acceptance on the simulator's images.

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/calibration/hand_eye_calibration.hpp>
#include <sarpd/calibration/opencv_hand_eye.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/handeye_capture.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::sim {
namespace {

TEST(HandEyeCaptures, CalibrateToIssueSevensAccuracy) {
  const auto dir = sarpd::testing::testDirectory() / "captures";
  HandEyeCaptureOptions options;
  options.world.calibration = sarpd::davinciCalibrationFile();
  options.world.seed = 3;
  options.arm = "PSM2";
  (void)recordHandEyeCaptures(options, dir);

  const calibration::CaptureSet set = calibration::readCaptureSet(dir);
  const std::optional<calibration::CaptureTruth> truth = calibration::readCaptureTruth(dir);
  ASSERT_TRUE(truth.has_value());
  ASSERT_EQ(set.images.size(), 20U);
  const camera::StereoRig rig = calibration::readCaptureRig(set);
  const kinematics::Psm psm(kinematics::builtinArm(set.arm_model),
                            kinematics::builtinTool(set.tool_model));
  std::vector<calibration::CaptureObservation> observations;
  double corner_sq = 0.0;
  std::size_t corner_n = 0;
  for (std::size_t j = 0; j < set.images.size(); ++j) {
    const cv::Mat image = cv::imread((dir / set.images[j].left).string());
    ASSERT_FALSE(image.empty());
    ASSERT_TRUE(std::filesystem::exists(dir / set.images[j].right));
    const cv::Mat right = cv::imread((dir / set.images[j].right).string());
    observations.push_back({calibration::detectCheckerboard(image, set.mount.board),
                            psm.fk(set.joints[j]).link(set.mount.link),
                            calibration::detectCheckerboard(right, set.mount.board)});
    const auto& found = observations.back().corners_px;
    if (!found) continue;
    // The detector's corners against the drawn truth (either reading): the noise drawn in.
    const auto& expected = truth->corners_left_px[j];
    double a = 0.0;
    double b = 0.0;
    for (std::size_t i = 0; i < found->size(); ++i) {
      a += ((*found)[i] - expected[i]).squaredNorm();
      b += ((*found)[found->size() - 1 - i] - expected[i]).squaredNorm();
    }
    corner_sq += std::min(a, b);
    corner_n += found->size();
  }
  const double corner_rms = std::sqrt(corner_sq / static_cast<double>(corner_n));
  EXPECT_GT(corner_rms, 0.2);  // the drawn 0.3 px, and what the detector adds
  EXPECT_LT(corner_rms, 0.5);

  // The paper's method (left images), against OpenCV's on the same images; then both cameras.
  const calibration::HandEyeCalibrationResult r =
      calibration::calibrateHandEye(rig.left, set.mount, observations);
  EXPECT_EQ(r.used, 18U);  // the two with a glare are not found
  EXPECT_EQ(r.images[19].reason, "board not found");
  const double t_error = (r.T_cam_base.translation() - truth->T_cam_base.translation()).norm();
  const double r_error =
      geometry::so3Minus(r.T_cam_base.linear(), truth->T_cam_base.linear()).norm() * 180.0 / M_PI;
  EXPECT_LT(t_error, 0.0005);
  EXPECT_LT(r_error, 0.1);
  EXPECT_NEAR(r.square_m / truth->square_m, 1.0, 0.005);
  EXPECT_LT(r.rms_px, 0.5);
  double best = 1e9;
  for (const auto& row : calibration::openCvHandEye(rig.left, set.mount, observations, r))
    if (row.ok)
      best =
          std::min(best, (row.T_cam_base.translation() - truth->T_cam_base.translation()).norm());
  EXPECT_LE(t_error, 0.5 * best);

  const calibration::HandEyeCalibrationResult both =
      calibration::calibrateHandEye(rig, set.mount, observations);
  std::size_t right_used = 0;
  for (const auto& im : both.images)
    right_used += im.right_used ? 1 : 0;
  EXPECT_GE(right_used, 15U);
  EXPECT_LT((both.T_cam_base.translation() - truth->T_cam_base.translation()).norm(), 0.0005);
  EXPECT_LT(both.rms_px, 0.5);
}

TEST(HandEyeCaptures, BadOptionsAndAnExistingFolderAreErrors) {
  const auto dir = sarpd::testing::testDirectory();
  HandEyeCaptureOptions options;
  options.world.calibration = sarpd::davinciCalibrationFile();
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)recordHandEyeCaptures(options, dir);
            }).find("exists already"),
            std::string::npos);
  options.arm = "PSM7";
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)recordHandEyeCaptures(options, dir / "x");
            }).find("no arm 'PSM7'"),
            std::string::npos);
  options.arm = "PSM1";
  options.captures = 2;
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)recordHandEyeCaptures(options, dir / "y");
            }).find("captures"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::sim

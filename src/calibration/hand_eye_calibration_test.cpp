// The hand-eye calibration (eq. 9-10) on synthetic corners with known truth.

#include <gtest/gtest.h>

#include <sarpd/calibration/hand_eye_calibration.hpp>
#include <sarpd/calibration/opencv_hand_eye.hpp>
#include <sarpd/testing/errors.hpp>

#include "calibration_test_util.hpp"

namespace sarpd::calibration {
namespace {

using testing::rotationErrorDeg;
using testing::syntheticCapture;
using testing::translationError;

TEST(HandEyeCalibration, FindsTheTruthFromTwentyNoisyImages) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    const testing::SyntheticCapture s = syntheticCapture(20, 0.3, seed);
    const HandEyeCalibrationResult r = calibrateHandEye(s.camera, s.design, s.observations);
    EXPECT_EQ(r.used, 20U);
    EXPECT_LT(translationError(r.T_cam_base, s.T_cam_base_true), 0.0005) << "seed " << seed;
    EXPECT_LT(rotationErrorDeg(r.T_cam_base, s.T_cam_base_true), 0.1) << "seed " << seed;
    EXPECT_NEAR(r.square_m / s.square_true, 1.0, 0.005);
    EXPECT_LT(r.rms_px, 0.5);
    EXPECT_GT(r.rms_px, 0.2);  // the noise is in the corners: a fit below it would be overfit
    // The average of the per-image estimates is a start, not the answer (the mounting error).
    EXPECT_GT(translationError(r.T_cam_base_initial, s.T_cam_base_true),
              2.0 * translationError(r.T_cam_base, s.T_cam_base_true));
    EXPECT_LT(translationError(r.T_link_board, s.T_link_board_true), 0.001);
  }
}

TEST(HandEyeCalibration, ExactCornersGiveTheExactAnswer) {
  const testing::SyntheticCapture s = syntheticCapture(12, 0.0, 4);
  const HandEyeCalibrationResult r = calibrateHandEye(s.camera, s.design, s.observations);
  EXPECT_LT(translationError(r.T_cam_base, s.T_cam_base_true), 1e-7);
  EXPECT_LT(rotationErrorDeg(r.T_cam_base, s.T_cam_base_true), 1e-5);
  EXPECT_NEAR(r.square_m, s.square_true, 1e-9);
  EXPECT_LT(r.rms_px, 1e-6);
}

TEST(HandEyeCalibration, HalvesTheTranslationErrorOfOpenCvsBestMethod) {
  const testing::SyntheticCapture s = syntheticCapture(20, 0.3, 5);
  const HandEyeCalibrationResult r = calibrateHandEye(s.camera, s.design, s.observations);
  const std::vector<OpenCvHandEyeRow> rows = openCvHandEye(s.camera, s.design, s.observations, r);
  ASSERT_EQ(rows.size(), 5U);
  double best = 1e9;
  for (const OpenCvHandEyeRow& row : rows) {
    ASSERT_TRUE(row.ok) << row.method << ": " << row.problem;
    best = std::min(best, translationError(row.T_cam_base, s.T_cam_base_true));
    // Each method is in the right place, if less precisely (within 2 cm and 1 degree).
    EXPECT_LT(translationError(row.T_cam_base, s.T_cam_base_true), 0.02) << row.method;
    EXPECT_LT(rotationErrorDeg(row.T_cam_base, s.T_cam_base_true), 1.0) << row.method;
  }
  EXPECT_LE(translationError(r.T_cam_base, s.T_cam_base_true), 0.5 * best);
}

TEST(HandEyeCalibration, BothCamerasOfTheRig) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    testing::SyntheticCapture s = syntheticCapture(20, 0.3, seed);
    // The right images read from the other end now and then: the solve finds which.
    for (std::size_t j = 0; j < s.observations.size(); j += 3)
      if (s.observations[j].right_corners_px)
        s.observations[j].right_corners_px = reversedCorners(*s.observations[j].right_corners_px);
    const HandEyeCalibrationResult left = calibrateHandEye(s.camera, s.design, s.observations);
    const HandEyeCalibrationResult both = calibrateHandEye(s.rig, s.design, s.observations);
    std::size_t right_used = 0;
    for (std::size_t j = 0; j < both.images.size(); ++j) {
      EXPECT_EQ(both.images[j].right_used, s.observations[j].right_corners_px.has_value());
      right_used += both.images[j].right_used ? 1 : 0;
      EXPECT_FALSE(left.images[j].right_used);
    }
    EXPECT_GT(right_used, 10U);
    EXPECT_LT(translationError(both.T_cam_base, s.T_cam_base_true), 0.0005) << "seed " << seed;
    EXPECT_LT(rotationErrorDeg(both.T_cam_base, s.T_cam_base_true), 0.1) << "seed " << seed;
    EXPECT_LT(both.rms_px, 0.5);
  }
}

TEST(HandEyeCalibration, ReadsEachImageFromTheRightEnd) {
  testing::SyntheticCapture s = syntheticCapture(10, 0.2, 6);
  for (std::size_t j = 0; j < s.observations.size(); j += 2)
    s.observations[j].corners_px = reversedCorners(*s.observations[j].corners_px);
  const HandEyeCalibrationResult r = calibrateHandEye(s.camera, s.design, s.observations);
  EXPECT_EQ(r.used, 10U);
  for (std::size_t j = 0; j < r.images.size(); ++j)
    EXPECT_EQ(r.images[j].reversed, j % 2 == 0) << "image " << j;
  EXPECT_LT(translationError(r.T_cam_base, s.T_cam_base_true), 0.0005);
}

TEST(HandEyeCalibration, RejectsImagesWithAReason) {
  testing::SyntheticCapture s = syntheticCapture(12, 0.2, 7);
  s.observations[2].corners_px.reset();                           // not found
  s.observations[5].T_base_link = s.observations[6].T_base_link;  // the wrong joints
  std::vector<geometry::Vec2>& bumped = *s.observations[8].corners_px;
  for (std::size_t i = 0; i < 10; ++i)
    bumped[i].x() += 3.0;  // a smeared detection
  const HandEyeCalibrationResult r = calibrateHandEye(s.camera, s.design, s.observations);
  EXPECT_EQ(r.used, 9U);
  EXPECT_EQ(r.images[2].reason, "board not found");
  EXPECT_FALSE(r.images[5].used);
  EXPECT_FALSE(r.images[5].reason.empty());
  EXPECT_FALSE(r.images[8].used);
  EXPECT_NE(r.images[8].reason.find("reprojection RMS"), std::string::npos) << r.images[8].reason;
  EXPECT_LT(translationError(r.T_cam_base, s.T_cam_base_true), 0.0005);
}

TEST(HandEyeCalibration, DegenerateDataIsAnErrorNamingTheCause) {
  const testing::SyntheticCapture s = syntheticCapture(6, 0.2, 8);
  std::vector<CaptureObservation> one_pose(5, s.observations[0]);
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)calibrateHandEye(s.camera, s.design, one_pose);
            }).find("in one pose"),
            std::string::npos);

  std::vector<CaptureObservation> two(s.observations.begin(), s.observations.begin() + 2);
  two.push_back(s.observations[2]);
  two.back().corners_px.reset();
  const std::string few =
      sarpd::testing::errorOf([&] { (void)calibrateHandEye(s.camera, s.design, two); });
  EXPECT_NE(few.find("only 2 usable images of 3"), std::string::npos) << few;
  EXPECT_NE(few.find("image 2: board not found"), std::string::npos) << few;

  std::vector<CaptureObservation> none = s.observations;
  for (CaptureObservation& o : none)
    o.corners_px.reset();
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)calibrateHandEye(s.camera, s.design, none);
            }).find("was not found in any of the 6 images"),
            std::string::npos);
}

TEST(HandEyeCalibration, RotationsAboutOneAxisAreDegenerate) {
  // Only the tool's roll changes: every motion turns about the shaft.
  testing::SyntheticCapture s = syntheticCapture(1, 0.0, 9);
  const kinematics::PsmJoints q0 = s.joints[0];
  std::vector<CaptureObservation> rolls;
  for (int k = -3; k <= 3; ++k) {
    kinematics::PsmJoints q = q0;
    q[3] += 0.1 * k;
    CaptureObservation o;
    o.T_base_link = s.psm.fk(q).link(s.design.link);
    const geometry::Pose T_cam_board = s.T_cam_base_true * o.T_base_link * s.T_link_board_true;
    std::vector<geometry::Vec2> px;
    for (const geometry::Vec3& c : boardCorners(s.design.board, s.square_true))
      px.push_back(*camera::project(s.camera, T_cam_board * c));
    o.corners_px = px;
    rolls.push_back(o);
  }
  const std::string e =
      sarpd::testing::errorOf([&] { (void)calibrateHandEye(s.camera, s.design, rolls); });
  EXPECT_NE(e.find("about one axis only"), std::string::npos) << e;
}

TEST(HandEyeCalibration, MeanRotationOfSymmetricTurnsIsTheCentre) {
  const geometry::Mat3 centre = geometry::so3Exp(geometry::Vec3(0.3, -0.2, 0.5));
  std::vector<geometry::Mat3> rotations;
  for (const geometry::Vec3& w : {geometry::Vec3(0.2, 0, 0), geometry::Vec3(-0.2, 0, 0),
                                  geometry::Vec3(0, 0.3, 0.1), geometry::Vec3(0, -0.3, -0.1)})
    rotations.push_back(centre * geometry::so3Exp(w));
  EXPECT_LT(geometry::so3Minus(meanRotation(rotations), centre).norm(), 1e-12);
}

TEST(HandEyeCalibration, OptionsNameTheField) {
  HandEyeCalibrationOptions o;
  o.huber_px = 0.0;
  EXPECT_NE(sarpd::testing::errorOf([&] { o.validate(); }).find("huber_px"), std::string::npos);
  o = {};
  o.min_images = 2;
  EXPECT_NE(sarpd::testing::errorOf([&] { o.validate(); }).find("min_images"), std::string::npos);
}

}  // namespace
}  // namespace sarpd::calibration

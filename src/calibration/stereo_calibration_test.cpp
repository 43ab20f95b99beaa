// Stereo calibration on synthetic views of the recorded da Vinci rig.

#include <random>

#include <gtest/gtest.h>

#include <sarpd/calibration/stereo_calibration.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::calibration {
namespace {

const camera::StereoRig& daVinciRig() {
  static const camera::StereoRig rig =
      camera::readOpenCvStereoCalibration(sarpd::davinciCalibrationFile(), 1e-3);
  return rig;
}

/// Views of an 8 x 5 board of 5 mm squares, 80-150 mm ahead, tilted up to 35 degrees, seen whole
/// by both cameras; corners with Gaussian noise of noise_px per axis.
std::vector<StereoView> syntheticViews(int count, double noise_px, std::uint64_t seed) {
  const camera::StereoRig& rig = daVinciRig();
  const CheckerboardSpec board{8, 5, 0.005};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<StereoView> views;
  while (static_cast<int>(views.size()) < count) {
    geometry::Pose T_cam_board = geometry::Pose::Identity();
    T_cam_board.linear() =
        geometry::so3Exp(geometry::Vec3(0.6 * u(rng), 0.6 * u(rng), 3.0 * u(rng)));
    const geometry::Vec3 centre(0.03 * u(rng), 0.02 * u(rng), 0.115 + 0.035 * u(rng));
    T_cam_board.translation() = centre - T_cam_board.linear() * geometry::Vec3(0.0175, 0.01, 0.0);
    StereoView view;
    std::vector<geometry::Vec2> l;
    std::vector<geometry::Vec2> r;
    bool whole = true;
    for (const geometry::Vec3& p : boardCorners(board)) {
      const auto a = camera::project(rig.left, T_cam_board * p);
      const auto b = camera::project(rig.right, rig.T_right_left * T_cam_board * p);
      if (!a || !b || a->x() < 10 || a->y() < 10 || a->x() > 709 || a->y() > 565 || b->x() < 10 ||
          b->y() < 10 || b->x() > 709 || b->y() > 565) {
        whole = false;
        break;
      }
      l.push_back(*a + geometry::Vec2(noise(rng), noise(rng)));
      r.push_back(*b + geometry::Vec2(noise(rng), noise(rng)));
    }
    if (!whole) continue;
    view.left = l;
    view.right = r;
    views.push_back(view);
  }
  return views;
}

TEST(StereoCalibration, RecoversTheDaVinciRig) {
  std::vector<StereoView> views = syntheticViews(25, 0.1, 1);
  // Some readings from the other end, and one view without its right image.
  views[3].right = reversedCorners(*views[3].right);
  views[4].left = reversedCorners(*views[4].left);
  views[7].right.reset();
  const StereoCalibrationResult r = calibrateStereo({8, 5, 0.005}, 720, 576, views);
  const camera::StereoRig& truth = daVinciRig();
  EXPECT_EQ(r.used, 24U);
  EXPECT_EQ(r.reasons[7], "board not found in the right image");
  EXPECT_LT(r.rms_px, 0.2);
  EXPECT_NEAR(r.rig.left.K.fx / truth.left.K.fx, 1.0, 0.005);
  EXPECT_NEAR(r.rig.right.K.fy / truth.right.K.fy, 1.0, 0.005);
  EXPECT_NEAR(r.rig.left.K.cx, truth.left.K.cx, 2.0);
  EXPECT_NEAR(r.rig.baseline() / truth.baseline(), 1.0, 0.01);
  EXPECT_LT(geometry::so3Minus(r.rig.T_right_left.linear(), truth.T_right_left.linear()).norm(),
            0.003);
}

TEST(StereoCalibration, TooFewViewsIsAnError) {
  std::vector<StereoView> views = syntheticViews(6, 0.1, 2);
  views[0].left.reset();
  views[1].left.reset();
  const std::string e = sarpd::testing::errorOf([&] {
    (void)calibrateStereo({8, 5, 0.005}, 720, 576, views);
  });
  EXPECT_NE(e.find("only 4 of 6 views show the board in both images"), std::string::npos) << e;
}

}  // namespace
}  // namespace sarpd::calibration

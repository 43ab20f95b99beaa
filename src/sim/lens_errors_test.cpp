#include <cmath>

#include <gtest/gtest.h>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/sim/lens_errors.hpp>

namespace sarpd::sim {
namespace {

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(davinciCalibrationFile(), 1e-3);
}

TEST(LensErrors, ZeroBoundsGiveTheCalibratedRig) {
  const camera::StereoRig rig = davinciRig();
  const LensErrorOptions none{.focal_scale_max = 0.0, .k1_max = 0.0, .baseline_max_m = 0.0};
  const camera::StereoRig truth = trueRig(rig, none, 3);
  EXPECT_DOUBLE_EQ(truth.left.K.fx, rig.left.K.fx);
  EXPECT_DOUBLE_EQ(truth.right.D.k[0], rig.right.D.k[0]);
  EXPECT_NEAR(truth.baseline(), rig.baseline(), 1e-15);
  EXPECT_NEAR(meanReprojectionShiftPx(rig, truth, 0.1), 0.0, 1e-9);
}

TEST(LensErrors, DrawsStayWithinTheirBounds) {
  const camera::StereoRig rig = davinciRig();
  const LensErrorOptions o;
  double largest_focal = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const camera::StereoRig t = trueRig(rig, o, seed);
    for (const auto& [calibrated, truth] : {std::pair{rig.left, t.left}, {rig.right, t.right}}) {
      const double scale = truth.K.fx / calibrated.K.fx;
      EXPECT_LE(std::abs(scale - 1.0), o.focal_scale_max + 1e-12);
      EXPECT_NEAR(truth.K.fy / calibrated.K.fy, scale, 1e-12) << "one focal length, both axes";
      EXPECT_LE(std::abs(truth.D.k[0] - calibrated.D.k[0]), o.k1_max + 1e-12);
      largest_focal = std::max(largest_focal, std::abs(scale - 1.0));
    }
    EXPECT_LE(std::abs(t.baseline() - rig.baseline()), o.baseline_max_m + 1e-12);
  }
  EXPECT_GT(largest_focal, 0.8 * o.focal_scale_max);
  EXPECT_NE(trueRig(rig, o, 1).left.K.fx, trueRig(rig, o, 2).left.K.fx);
}

// A focal length 1 % long moves a point at image radius r by about 1 % of r: over the inner
// grid of a 640 x 480 image, a few pixels.
TEST(LensErrors, ReprojectionShiftGrowsWithTheFocalError) {
  const camera::StereoRig rig = davinciRig();
  camera::StereoRig longer = rig;
  longer.left.K.fx *= 1.01;
  longer.left.K.fy *= 1.01;
  longer.right.K.fx *= 1.01;
  longer.right.K.fy *= 1.01;
  const double one_pct = meanReprojectionShiftPx(rig, longer, 0.1);
  EXPECT_GT(one_pct, 0.5);
  EXPECT_LT(one_pct, 5.0);
  longer.left.K.fx *= 1.01;
  longer.left.K.fy *= 1.01;
  EXPECT_GT(meanReprojectionShiftPx(rig, longer, 0.1), one_pct);
}

TEST(LensErrors, OptionsNameTheBadField) {
  LensErrorOptions o;
  o.k1_max = -0.1;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LensErrorOptions.k1_max"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sarpd::sim

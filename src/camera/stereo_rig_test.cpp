#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

void expectInvalid(const StereoRig& rig, const std::string& field) {
  try {
    rig.validate();
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("StereoRig." + field + ":", 0), 0u) << e.what();
  }
}

TEST(StereoRig, BaselineIsTheDistanceBetweenTheOpticalCentres) {
  const StereoRig rig = testing::daVinciRig();
  // Hand computation: sqrt(5.456^2 + 0.093^2 + 0.418^2) mm.
  EXPECT_NEAR(rig.baseline(), 5.4727789102e-3, 1e-12);
  // The right camera's centre in the left frame is as far from the left centre.
  EXPECT_NEAR((rig.T_right_left.inverse() * Vec3::Zero()).norm(), rig.baseline(), 1e-15);
}

// The same lenses on another sensor: a point lands at the same place relative to the image, so
// its pixel scales with the size (centres mapped as (u + 0.5) s - 0.5); the baseline stays.
TEST(StereoRig, ResampledScalesPixelsNotTheLens) {
  const StereoRig rig = testing::daVinciRig();
  const StereoRig hd = rig.resampled(1920, 1080);
  EXPECT_EQ(hd.left.width, 1920);
  EXPECT_EQ(hd.right.height, 1080);
  EXPECT_EQ(hd.left.D, rig.left.D);
  EXPECT_DOUBLE_EQ(hd.baseline(), rig.baseline());
  EXPECT_NO_THROW(hd.validate());
  const double sx = 1920.0 / rig.left.width;
  const double sy = 1080.0 / rig.left.height;
  for (const Vec3& p : {Vec3(0.01, -0.02, 0.1), Vec3(-0.03, 0.01, 0.08), Vec3(0.0, 0.0, 0.2)}) {
    const auto uv = project(rig.left, p);
    const auto uv_hd = project(hd.left, p);
    ASSERT_TRUE(uv && uv_hd);
    EXPECT_NEAR(uv_hd->x(), (uv->x() + 0.5) * sx - 0.5, 1e-9);
    EXPECT_NEAR(uv_hd->y(), (uv->y() + 0.5) * sy - 0.5, 1e-9);
  }
  EXPECT_THROW((void)rig.resampled(0, 1080), Error);
}

TEST(StereoRig, ValidateNamesTheCameraAndField) {
  EXPECT_NO_THROW(testing::daVinciRig().validate());
  StereoRig rig = testing::daVinciRig();
  rig.left.K.fx = 0.0;
  expectInvalid(rig, "left.K.fx");
  rig = testing::daVinciRig();
  rig.right.width = 0;
  expectInvalid(rig, "right.width");
  rig = testing::daVinciRig();
  rig.T_right_left.translation().setZero();
  expectInvalid(rig, "T_right_left");
  rig = testing::daVinciRig();
  rig.T_right_left.linear() *= 1.1;
  expectInvalid(rig, "T_right_left");
  rig = testing::daVinciRig();
  rig.T_right_left.translation().x() = std::nan("");
  expectInvalid(rig, "T_right_left");
}

}  // namespace
}  // namespace sarpd::camera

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

// dVRK's base frame from measured_cp and local/measured_cp (base_frame.hpp).

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sarpd/ros/base_frame.hpp>

namespace sarpd::ros1 {
namespace {

constexpr TimeNs kMs = 1'000'000;

Pose pose(double x, double y, double z, double angle, const Eigen::Vector3d& axis) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(BaseFrameEstimate, TheBaseFrameIsMeasuredTimesInverseLocalOfTwoPosesTakenTogether) {
  const Pose base = pose(0.1, -0.2, 0.05, 0.7, {0.2, 1.0, -0.3});
  BaseFrameEstimate e;
  EXPECT_FALSE(e.T_frame_base());
  for (int i = 0; i < 5; ++i) {
    const Pose local = pose(0.01 * i, 0.02, -0.1, 0.1 * i, {1.0, 0.0, 0.2});
    // Either topic may come first.
    if (i % 2 == 0) {
      e.addLocal(i * 10 * kMs, local);
      e.addMeasured(i * 10 * kMs, base * local);
    } else {
      e.addMeasured(i * 10 * kMs, base * local);
      e.addLocal(i * 10 * kMs, local);
    }
    ASSERT_TRUE(e.T_frame_base());
    EXPECT_TRUE(e.T_frame_base()->isApprox(base, 1e-12)) << i;
  }
  EXPECT_EQ(e.pairs(), 5U);
}

TEST(BaseFrameEstimate, PosesOfDifferentMomentsAreNotPaired) {
  BaseFrameEstimate e(500'000);
  e.addLocal(0, pose(0.0, 0.0, -0.1, 0.0, {1.0, 0.0, 0.0}));
  e.addMeasured(2 * kMs, pose(0.3, 0.0, -0.1, 0.0, {1.0, 0.0, 0.0}));
  EXPECT_FALSE(e.T_frame_base());
  EXPECT_EQ(e.pairs(), 0U);
  // A base frame changed at run time (set_base_frame): the newest pair is the estimate.
  e.addLocal(2 * kMs, pose(0.0, 0.0, -0.1, 0.0, {1.0, 0.0, 0.0}));
  ASSERT_TRUE(e.T_frame_base());
  EXPECT_NEAR(e.T_frame_base()->translation().x(), 0.3, 1e-12);
  e.addMeasured(3 * kMs, pose(0.5, 0.0, -0.1, 0.0, {1.0, 0.0, 0.0}));
  e.addLocal(3 * kMs, pose(0.0, 0.0, -0.1, 0.0, {1.0, 0.0, 0.0}));
  EXPECT_NEAR(e.T_frame_base()->translation().x(), 0.5, 1e-12);
}

}  // namespace
}  // namespace sarpd::ros1

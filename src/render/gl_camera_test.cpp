#include <random>

#include <gtest/gtest.h>

#include <sarpd/render/gl_camera.hpp>

namespace sarpd::render {
namespace {

TEST(GlCamera, ProjectionPutsPointsAtOpenCvPixels) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    camera::Intrinsics K{500.0 + 500.0 * u01(rng), 500.0 + 500.0 * u01(rng), 300 + 50 * u01(rng),
                         200 + 50 * u01(rng)};
    const int w = 640;
    const int h = 480;
    const Eigen::Matrix4f P = glProjectionFromVisionIntrinsics(K, w, h, 0.01, 10.0);
    const geometry::Vec3 p(u01(rng) - 0.5, u01(rng) - 0.5, 0.5 + u01(rng));
    geometry::Vec2 uv;
    ASSERT_TRUE(glPixelFromVisionPoint(P, w, h, p, uv));
    // The pinhole model by hand (OpenCV: pixel centres at integers).
    const double u = K.fx * p.x() / p.z() + K.cx;
    const double v = K.fy * p.y() / p.z() + K.cy;
    EXPECT_NEAR(uv.x(), u, 1e-3);
    EXPECT_NEAR(uv.y(), v, 1e-3);
  }
}

TEST(GlCamera, DepthRangeMapsNearAndFar) {
  const camera::Intrinsics K{800, 800, 320, 240};
  const Eigen::Matrix4d P = glProjectionFromVisionIntrinsics(K, 640, 480, 0.1, 5.0).cast<double>();
  const auto ndc_z = [&](double z) {
    const Eigen::Vector4d clip = P * Eigen::Vector4d(0, 0, -z, 1);  // GL eye z = -vision z
    return clip.z() / clip.w();
  };
  EXPECT_NEAR(ndc_z(0.1), -1.0, 1e-5);
  EXPECT_NEAR(ndc_z(5.0), 1.0, 1e-5);
  EXPECT_LT(ndc_z(1.0), ndc_z(2.0));
}

TEST(GlCamera, ViewFlipsYAndZ) {
  geometry::Pose T_cam_world = geometry::Pose::Identity();
  T_cam_world.translation() = geometry::Vec3(0.1, 0.2, 0.3);
  const Eigen::Matrix4f V = glViewFromVisionPose(T_cam_world);
  const Eigen::Vector4f p = V * Eigen::Vector4f(0.0F, 0.0F, 1.0F, 1.0F);
  EXPECT_NEAR(p.x(), 0.1F, 1e-6F);
  EXPECT_NEAR(p.y(), -0.2F, 1e-6F);
  EXPECT_NEAR(p.z(), -1.3F, 1e-6F);  // in front of the camera: negative GL eye z

  geometry::Pose T_right_left = geometry::Pose::Identity();
  T_right_left.translation() = geometry::Vec3(-0.005, 0.0, 0.0);
  const Eigen::Matrix4f R = glViewRightEyeFromVisionPose(T_right_left, T_cam_world);
  const Eigen::Vector4f q = R * Eigen::Vector4f(0.0F, 0.0F, 1.0F, 1.0F);
  EXPECT_NEAR(q.x(), 0.095F, 1e-6F);
}

}  // namespace
}  // namespace sarpd::render

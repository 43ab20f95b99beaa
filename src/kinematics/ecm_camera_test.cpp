#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ecm_camera.hpp>

namespace sarpd::kinematics {
namespace {

EcmCamera classicCamera() {
  Pose T_tip_cam = Pose::Identity();
  T_tip_cam.translation() = Eigen::Vector3d(-0.0025, 0.0, 0.0);
  return EcmCamera{Ecm(builtinEcm("ECM-Classic")), T_tip_cam};
}

TEST(EcmCamera, TheCameraLooksAlongTheShaftFromTheTip) {
  const EcmCamera camera = classicCamera();
  const EcmJoints q{0.1, -0.2, 0.06, 0.3};
  const Pose T_ecmbase_cam = camera.cameraInBase(q);
  // The shaft passes through the RCM (the base's origin): the camera's axis, from its optical
  // centre moved back onto the shaft, points away from the RCM.
  const Eigen::Vector3d on_shaft = T_ecmbase_cam * Eigen::Vector3d(0.0025, 0.0, 0.0);
  EXPECT_NEAR(on_shaft.norm(), camera.ecm.tipDistance(q[2]), 1e-9);
  EXPECT_NEAR(on_shaft.normalized().dot(T_ecmbase_cam.linear().col(2)), 1.0, 1e-9);
}

TEST(EcmCamera, TheMotionMapsAPointBetweenTheTwoCameras) {
  const EcmCamera camera = classicCamera();
  const EcmJoints q_from{0.0, 0.0, 0.05, 0.0};
  const EcmJoints q_to{0.15, -0.1, 0.07, 0.2};
  const Eigen::Vector3d p_ecmbase(0.01, -0.02, -0.12);
  const Eigen::Vector3d p_from = camera.cameraInBase(q_from).inverse() * p_ecmbase;
  const Eigen::Vector3d p_to = camera.cameraInBase(q_to).inverse() * p_ecmbase;
  EXPECT_LT((camera.cameraMotion(q_to, q_from) * p_from - p_to).norm(), 1e-12);
  EXPECT_TRUE(camera.cameraMotion(q_from, q_from).isApprox(Pose::Identity(), 1e-12));
}

TEST(EcmCamera, NonFiniteJointsAreSaid) {
  EXPECT_TRUE(finiteJoints({0.0, 0.1, 0.05, 0.0}));
  EXPECT_FALSE(finiteJoints({0.0, std::numeric_limits<double>::quiet_NaN(), 0.05, 0.0}));
  EXPECT_FALSE(finiteJoints({0.0, 0.0, std::numeric_limits<double>::infinity(), 0.0}));
  const Pose T = classicCamera().cameraInBase({std::nan(""), 0.0, 0.05, 0.0});
  EXPECT_FALSE(T.matrix().allFinite());
}

}  // namespace
}  // namespace sarpd::kinematics

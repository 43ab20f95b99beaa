#include <random>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <sarpd/camera/camera_info.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/so3.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

using geometry::Mat3;

void expectSameRig(const StereoRig& a, const StereoRig& b, double rotation_tol, double metres_tol) {
  EXPECT_EQ(a.left, b.left);
  EXPECT_EQ(a.right, b.right);
  EXPECT_LT(geometry::rotationAngle(a.T_right_left.linear().transpose() * b.T_right_left.linear()),
            rotation_tol);
  EXPECT_LT((a.T_right_left.translation() - b.T_right_left.translation()).norm(), metres_tol);
}

void expectError(const auto& f, const std::string& start) {
  try {
    f();
    ADD_FAILURE() << "no error, expected " << start;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(start, 0), 0u) << e.what();
  }
}

TEST(CameraInfo, MonoInfoIsIdentityRectificationAndKZero) {
  const CameraModel camera = testing::hdRational();
  const CameraInfo info = cameraInfoFromModel(camera, "hd");
  EXPECT_EQ(info.camera_name, "hd");
  EXPECT_EQ(info.image_width, 1920);
  EXPECT_EQ(info.distortion_model, DistortionModel::kRationalPolynomial);
  ASSERT_EQ(info.distortion_coefficients.size(), 8);
  EXPECT_EQ(info.distortion_coefficients[5], 0.05);
  EXPECT_EQ(info.camera_matrix(0, 2), 962.3);
  EXPECT_EQ(info.rectification_matrix, Eigen::Matrix3d::Identity());
  EXPECT_EQ(info.projection_matrix.leftCols<3>(), info.camera_matrix);
  EXPECT_TRUE(info.projection_matrix.col(3).isZero(0.0));
  EXPECT_EQ(cameraModelFromInfo(info), camera);
}

TEST(CameraInfo, NoDistortionIsWrittenAsPlumbBobZeros) {
  CameraModel camera = testing::daVinciLeft();
  camera.D = Distortion{};
  const CameraInfo info = cameraInfoFromModel(camera, "pinhole");
  EXPECT_EQ(info.distortion_model, DistortionModel::kPlumbBob);
  EXPECT_EQ(info.distortion_coefficients, Eigen::VectorXd::Zero(5));
  const CameraModel back = cameraModelFromInfo(info);
  EXPECT_EQ(back.D.k, camera.D.k);
}

TEST(CameraInfo, PlumbBobWithFourCoefficientsHasZeroK3) {
  CameraInfo info = cameraInfoFromModel(testing::daVinciLeft(), "left");
  info.distortion_coefficients = Eigen::Vector4d(-0.2, 0.1, 0.001, 0.002);
  const CameraModel camera = cameraModelFromInfo(info);
  EXPECT_EQ(camera.D, Distortion::plumbBob(-0.2, 0.1, 0.001, 0.002, 0.0));
}

TEST(CameraInfo, StereoRigSurvivesRectifiedCameraInfos) {
  const StereoRig rig = testing::daVinciRig();
  const auto [left, right] = cameraInfosFromStereoRig(rig, "l", "r");
  EXPECT_EQ(left.camera_name, "l");
  EXPECT_EQ(right.camera_name, "r");
  expectSameRig(stereoRigFromCameraInfos(left, right), rig, 1e-12, 1e-15);
}

TEST(CameraInfo, WrittenRectificationIsTheRealOne) {
  // Independent check of R and P: a 3D point seen by each camera through its own R and the
  // rectified intrinsics lands on the same row in both rectified images (what rectification
  // means), with disparity f B / Z; and the right P applied to the point in the left rectified
  // frame (ROS' meaning of P for the second camera) gives the right camera's pixel.
  const StereoRig rig = testing::daVinciRig();
  const auto [left, right] = cameraInfosFromStereoRig(rig, "l", "r");
  EXPECT_TRUE(geometry::isRotation(left.rectification_matrix, 1e-12));
  EXPECT_TRUE(geometry::isRotation(right.rectification_matrix, 1e-12));
  const Mat3 K_rect = left.projection_matrix.leftCols<3>();
  EXPECT_EQ(K_rect, right.projection_matrix.leftCols<3>());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> coord(-0.03, 0.03);
  std::uniform_real_distribution<double> depth(0.03, 0.2);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p_left(coord(rng), coord(rng), depth(rng));
    const Vec3 p_rect_left = left.rectification_matrix * p_left;
    const Vec3 p_rect_right = right.rectification_matrix * (rig.T_right_left * p_left);
    const Vec2 a = (K_rect * p_rect_left).hnormalized();
    const Vec2 b = (K_rect * p_rect_right).hnormalized();
    EXPECT_NEAR(a.y(), b.y(), 1e-9);
    EXPECT_NEAR(a.x() - b.x(), K_rect(0, 0) * rig.baseline() / p_rect_left.z(), 1e-9);
    EXPECT_NEAR(p_rect_right.z(), p_rect_left.z(), 1e-15);
    const Vec2 c = (right.projection_matrix * p_rect_left.homogeneous()).hnormalized();
    EXPECT_LT((c - b).norm(), 1e-9);
  }
}

TEST(CameraInfo, StereoRigFromHandBuiltInfos) {
  // Rectified frames built by hand: R_left arbitrary, R_right = R_left * R^T so that
  // R_right * (R p + t) = R_left p + R_right t; the rectified offset R_right t is put in P's
  // fourth column as camera_calibration does (P03 = fx' tx, P13 = fy' ty).
  const Mat3 R = geometry::so3Exp(Vec3(0.02, -0.05, 0.01));
  const Vec3 t(-4.9e-3, 0.3e-3, 0.2e-3);
  const Mat3 R_left = geometry::so3Exp(Vec3(-0.01, 0.04, 0.03));
  const Mat3 R_right = R_left * R.transpose();
  const Vec3 t_rect = R_right * t;
  CameraInfo left = cameraInfoFromModel(testing::daVinciLeft(), "l");
  CameraInfo right = cameraInfoFromModel(testing::daVinciRight(), "r");
  Mat34 P = Mat34::Zero();
  P << 900.0, 0.0, 350.0, 0.0, 0.0, 910.0, 280.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  left.rectification_matrix = R_left;
  left.projection_matrix = P;
  right.rectification_matrix = R_right;
  right.projection_matrix = P;
  right.projection_matrix(0, 3) = 900.0 * t_rect.x();
  right.projection_matrix(1, 3) = 910.0 * t_rect.y();
  // The z offset (ROS always has 0 there) exercises the general decomposition P = K' [I | t].
  right.projection_matrix(2, 3) = t_rect.z();
  right.projection_matrix(0, 3) += 350.0 * t_rect.z();
  right.projection_matrix(1, 3) += 280.0 * t_rect.z();
  const StereoRig rig = stereoRigFromCameraInfos(left, right);
  EXPECT_LT(geometry::rotationAngle(rig.T_right_left.linear().transpose() * R), 1e-12);
  EXPECT_LT((rig.T_right_left.translation() - t).norm(), 1e-15);
}

TEST(CameraInfo, BadInfosNameTheCameraAndField) {
  const CameraInfo mono = cameraInfoFromModel(testing::daVinciLeft(), "mono");
  expectError([&] { (void)stereoRigFromCameraInfos(mono, mono); },
              "CameraInfo[right].projection_matrix: ");

  // Named copies, not a structured binding: clang 14 cannot capture a binding in a lambda.
  const std::pair<CameraInfo, CameraInfo> infos =
      cameraInfosFromStereoRig(testing::daVinciRig(), "l", "r");
  const CameraInfo& left = infos.first;
  const CameraInfo& right = infos.second;
  CameraInfo skewed = left;
  skewed.camera_matrix(0, 1) = 0.5;
  expectError([&] { (void)cameraModelFromInfo(skewed); },
              "CameraInfo.camera_matrix: non-zero skew");
  expectError([&] { (void)stereoRigFromCameraInfos(skewed, right); },
              "CameraInfo[left].camera_matrix: non-zero skew");

  CameraInfo bent = right;
  bent.rectification_matrix(0, 0) = 1.1;
  expectError([&] { (void)stereoRigFromCameraInfos(left, bent); },
              "CameraInfo[right].rectification_matrix: not a rotation");

  CameraInfo wrong_count = left;
  wrong_count.distortion_model = DistortionModel::kRationalPolynomial;
  expectError([&] { (void)cameraModelFromInfo(wrong_count); },
              "CameraInfo.distortion_coefficients: rational_polynomial takes 8");

  CameraInfo no_size = left;
  no_size.image_height = 0;
  expectError([&] { (void)cameraModelFromInfo(no_size); }, "CameraInfo.image_height: ");

  StereoRig mixed = testing::daVinciRig();
  mixed.right.width = 640;
  expectError([&] { (void)cameraInfosFromStereoRig(mixed, "l", "r"); }, "StereoRig.right.width: ");
}

}  // namespace
}  // namespace sarpd::camera

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

using geometry::Vec6;
using sarpd::testing::checkJacobians;
using sarpd::testing::JacobianCase;
using sarpd::testing::uniformVector;

std::vector<CameraModel> allCameras() {
  return {testing::daVinciLeft(), testing::daVinciRight(), testing::hdRational()};
}

cv::Mat cvK(const CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.K.fx, 0.0, c.K.cx, 0.0, c.K.fy, c.K.cy, 0.0, 0.0, 1.0);
}

cv::Mat cvD(const CameraModel& c) {
  const int n = distortionCoefficientCount(c.D.model);
  cv::Mat D(1, n, CV_64F);
  for (int i = 0; i < n; ++i)
    D.at<double>(0, i) = c.D.k[static_cast<std::size_t>(i)];
  return D;
}

// Puts a measured number in the test's XML report (--gtest_output=xml).
void record(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, fmt::format("{:.3g}", value));
}

std::string describe(const Eigen::MatrixXd& v) {
  std::ostringstream os;
  os << v.transpose();
  return os.str();
}

// Random point in front of the camera, roughly inside a 110 degree field of view.
Vec3 randomPointInFront(std::mt19937& rng) {
  std::uniform_real_distribution<double> depth(0.01, 0.5);
  std::uniform_real_distribution<double> slope(-0.75, 0.75);
  const double z = depth(rng);
  return {slope(rng) * z, slope(rng) * z, z};
}

TEST(CameraModel, ProjectEqualsOpenCvProjectPoints) {
  std::mt19937 rng(1);
  for (const CameraModel& camera : allCameras()) {
    std::vector<cv::Point3d> points;
    for (int i = 0; i < 5000; ++i) {
      const Vec3 p = randomPointInFront(rng);
      points.emplace_back(p.x(), p.y(), p.z());
    }
    std::vector<cv::Point2d> reference;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cvK(camera), cvD(camera),
                      reference);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto uv = project(camera, Vec3(points[i].x, points[i].y, points[i].z));
      ASSERT_TRUE(uv.has_value());
      worst = std::max(worst, std::hypot(uv->x() - reference[i].x, uv->y() - reference[i].y));
    }
    record(fmt::format("worst_px_fx{:.0f}", camera.K.fx), worst);
    EXPECT_LT(worst, 1e-9) << distortionModelName(camera.D.model) << " fx " << camera.K.fx;
  }
}

TEST(CameraModel, ProjectRejectsPointsNotInFront) {
  const CameraModel camera = testing::daVinciLeft();
  EXPECT_FALSE(project(camera, Vec3(0.01, 0.0, 0.0)).has_value());
  EXPECT_FALSE(project(camera, Vec3(0.01, 0.0, -0.1)).has_value());
  EXPECT_FALSE(project(camera, Vec3(0.0, 0.0, 1e-9)).has_value());
  EXPECT_FALSE(project(camera, Vec3(0.0, 0.0, std::nan(""))).has_value());
  EXPECT_TRUE(project(camera, Vec3(0.0, 0.0, 2e-9)).has_value());
  EXPECT_FALSE(projectFromFrame(camera, Pose::Identity(), Vec3(0.0, 0.0, -1.0)).has_value());
}

TEST(CameraModel, ProjectOfTheOpticalAxisIsThePrincipalPoint) {
  // Hand computation: x = y = 0 is undistorted by every model.
  for (const CameraModel& camera : allCameras()) {
    const auto uv = project(camera, Vec3(0.0, 0.0, 0.1));
    ASSERT_TRUE(uv.has_value());
    EXPECT_DOUBLE_EQ(uv->x(), camera.K.cx);
    EXPECT_DOUBLE_EQ(uv->y(), camera.K.cy);
  }
}

TEST(CameraModel, DistortNormalizedJacobian) {
  const std::vector<CameraModel> cameras = allCameras();
  EXPECT_TRUE(checkJacobians("d xy_d / d xy", [&](std::mt19937& rng) {
    const Distortion D = cameras[rng() % cameras.size()].D;
    const Vec2 xy = uniformVector(rng, 2, -0.7, 0.7);
    Mat2 J;
    const Vec2 xy_d = distortNormalized(D, xy, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
                          return distortNormalized(D, xy + delta) - xy_d;
                        },
                        "xy = " + describe(xy)};
  }));
}

TEST(CameraModel, ProjectJacobian) {
  const std::vector<CameraModel> cameras = allCameras();
  EXPECT_TRUE(checkJacobians("d uv / d p_cam", [&](std::mt19937& rng) {
    const CameraModel camera = cameras[rng() % cameras.size()];
    const Vec3 p = randomPointInFront(rng);
    Mat23 J;
    const Vec2 uv = *project(camera, p, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
                          return *project(camera, p + delta) - uv;
                        },
                        "p_cam = " + describe(p)};
  }));
}

struct FrameCase {
  CameraModel camera;
  Pose T_cam_ref;
  Vec3 p_ref;
};

FrameCase randomFrameCase(std::mt19937& rng, const std::vector<CameraModel>& cameras) {
  FrameCase c;
  c.camera = cameras[rng() % cameras.size()];
  Vec6 tau;
  tau << uniformVector(rng, 3, -0.2, 0.2), uniformVector(rng, 3, -3.0, 3.0);
  c.T_cam_ref = geometry::se3Exp(tau);
  c.p_ref = c.T_cam_ref.inverse() * randomPointInFront(rng);
  return c;
}

TEST(CameraModel, ProjectFromFrameJacobianOfThePoint) {
  const std::vector<CameraModel> cameras = allCameras();
  EXPECT_TRUE(checkJacobians("d uv / d p_ref", [&](std::mt19937& rng) {
    const FrameCase c = randomFrameCase(rng, cameras);
    Mat23 J;
    const Vec2 uv = *projectFromFrame(c.camera, c.T_cam_ref, c.p_ref, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
                          return *projectFromFrame(c.camera, c.T_cam_ref, c.p_ref + delta) - uv;
                        },
                        "p_ref = " + describe(c.p_ref)};
  }));
}

TEST(CameraModel, ProjectFromFrameJacobianOfTheLeftPosePerturbation) {
  const std::vector<CameraModel> cameras = allCameras();
  EXPECT_TRUE(checkJacobians("d uv / d xi (T <- Exp(xi) T)", [&](std::mt19937& rng) {
    const FrameCase c = randomFrameCase(rng, cameras);
    Mat26 J;
    const Vec2 uv = *projectFromFrame(c.camera, c.T_cam_ref, c.p_ref, nullptr, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
                          const Pose T = geometry::se3Exp(Vec6(delta)) * c.T_cam_ref;
                          return *projectFromFrame(c.camera, T, c.p_ref) - uv;
                        },
                        "p_ref = " + describe(c.p_ref)};
  }));
}

TEST(CameraModel, ProjectFromFrameEqualsProjectOfTheTransformedPoint) {
  std::mt19937 rng(3);
  const std::vector<CameraModel> cameras = allCameras();
  for (int i = 0; i < 100; ++i) {
    const FrameCase c = randomFrameCase(rng, cameras);
    const Vec3 p_cam = c.T_cam_ref.matrix().topLeftCorner<3, 3>() * c.p_ref +
                       c.T_cam_ref.matrix().topRightCorner<3, 1>();
    const Vec2 a = *projectFromFrame(c.camera, c.T_cam_ref, c.p_ref);
    const Vec2 b = *project(c.camera, p_cam);
    EXPECT_LT((a - b).norm(), 1e-9);
  }
}

// Distorted pixels spread over the whole image, corners included.
std::vector<Vec2> imagePixels(const CameraModel& camera, int step) {
  std::vector<Vec2> pixels;
  for (int v = 0; v < camera.height; v += step)
    for (int u = 0; u < camera.width; u += step)
      pixels.emplace_back(static_cast<double>(u), static_cast<double>(v));
  for (const double u : {0.0, static_cast<double>(camera.width - 1)})
    for (const double v : {0.0, static_cast<double>(camera.height - 1)})
      pixels.emplace_back(u, v);
  return pixels;
}

TEST(CameraModel, UndistortThenDistortRoundTrip) {
  for (const CameraModel& camera : allCameras()) {
    double worst = 0.0;
    for (const Vec2& uv : imagePixels(camera, 7)) {
      const auto xy = undistortToNormalized(camera, uv);
      ASSERT_TRUE(xy.has_value()) << uv.transpose();
      const auto back = project(camera, Vec3(xy->x(), xy->y(), 1.0));
      ASSERT_TRUE(back.has_value());
      worst = std::max(worst, (*back - uv).norm());
    }
    record(fmt::format("worst_px_fx{:.0f}", camera.K.fx), worst);
    EXPECT_LT(worst, 1e-9) << "px, fx " << camera.K.fx;
  }
}

TEST(CameraModel, DistortThenUndistortRoundTrip) {
  std::mt19937 rng(5);
  for (const CameraModel& camera : allCameras()) {
    for (int i = 0; i < 2000; ++i) {
      const Vec2 xy = uniformVector(rng, 2, -0.5, 0.5);
      const Vec2 uv = *project(camera, Vec3(xy.x(), xy.y(), 1.0));
      const auto back = undistortToNormalized(camera, uv);
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - xy).norm(), 1e-12);
    }
  }
}

std::vector<cv::Point2d> cvUndistort(const CameraModel& camera, const std::vector<Vec2>& pixels,
                                     const cv::TermCriteria& criteria, cv::InputArray P) {
  std::vector<cv::Point2d> src;
  for (const Vec2& uv : pixels)
    src.emplace_back(uv.x(), uv.y());
  std::vector<cv::Point2d> dst;
  cv::undistortPoints(src, dst, cvK(camera), cvD(camera), cv::noArray(), P, criteria);
  return dst;
}

const cv::TermCriteria kTightCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-14);

TEST(CameraModel, UndistortAgreesWithOpenCvUndistortPoints) {
  for (const CameraModel& camera : allCameras()) {
    const std::vector<Vec2> pixels = imagePixels(camera, 5);
    const std::vector<cv::Point2d> reference =
        cvUndistort(camera, pixels, kTightCriteria, cv::noArray());
    double worst = 0.0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const auto xy = undistortToNormalized(camera, pixels[i]);
      ASSERT_TRUE(xy.has_value());
      worst = std::max(worst, std::hypot(xy->x() - reference[i].x, xy->y() - reference[i].y));
    }
    record(fmt::format("worst_px_fx{:.0f}", camera.K.fx), worst * camera.K.fx);
    EXPECT_LT(worst * camera.K.fx, 1e-6) << "px, fx " << camera.K.fx;
  }
}

TEST(CameraModel, UndistortPixelAgreesWithOpenCvNewCameraMatrix) {
  const CameraModel camera = testing::daVinciRight();
  const Intrinsics K_pinhole{700.0, 720.0, 400.0, 300.0};
  const std::vector<Vec2> pixels = imagePixels(camera, 11);
  const std::vector<cv::Point2d> reference = cvUndistort(
      camera, pixels, kTightCriteria,
      cv::Mat(cv::Matx33d(K_pinhole.fx, 0, K_pinhole.cx, 0, K_pinhole.fy, K_pinhole.cy, 0, 0, 1)));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto uv = undistortPixel(camera, pixels[i], K_pinhole);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), reference[i].x, 1e-6);
    EXPECT_NEAR(uv->y(), reference[i].y, 1e-6);
  }
}

TEST(CameraModel, NewtonIsMoreAccurateThanOpenCvDefaultIterations) {
  // cv::undistortPoints' default is 5 fixed-point steps: visibly off at the corners of the
  // strongly distorted da Vinci right camera. Compare each with the forward model.
  const CameraModel camera = testing::daVinciRight();
  const std::vector<Vec2> corners = {{0.0, 0.0}, {719.0, 0.0}, {0.0, 575.0}, {719.0, 575.0}};
  const std::vector<cv::Point2d> opencv = cvUndistort(
      camera, corners, cv::TermCriteria(cv::TermCriteria::COUNT, 5, 0.0), cv::noArray());
  double worst_opencv = 0.0;
  double worst_newton = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 uv_opencv = *project(camera, Vec3(opencv[i].x, opencv[i].y, 1.0));
    const auto xy = undistortToNormalized(camera, corners[i]);
    ASSERT_TRUE(xy.has_value());
    const Vec2 uv_newton = *project(camera, Vec3(xy->x(), xy->y(), 1.0));
    worst_opencv = std::max(worst_opencv, (uv_opencv - corners[i]).norm());
    worst_newton = std::max(worst_newton, (uv_newton - corners[i]).norm());
  }
  record("opencv_default_worst_px", worst_opencv);
  record("newton_worst_px", worst_newton);
  EXPECT_LT(worst_newton, 1e-9);
  EXPECT_GT(worst_opencv, 1e3 * worst_newton);
}

TEST(CameraModel, UndistortFailsWhereTheLensModelHasNoPreimage) {
  // r_d = r (1 - 0.5 r^2) peaks at r = sqrt(2/3) with r_d = 0.544: nothing distorts to r_d = 0.6,
  // and the outer branch (r > 0.816) is not a physical preimage.
  const Distortion D = Distortion::plumbBob(-0.5, 0.0, 0.0, 0.0, 0.0);
  EXPECT_FALSE(undistortNormalized(D, Vec2(0.6, 0.0), Vec2(0.6, 0.0)).has_value());
  const Vec2 outer(0.9, 0.0);  // distorts to 0.5355, whose physical preimage is r ~ 0.65
  const Vec2 target = distortNormalized(D, outer);
  EXPECT_FALSE(undistortNormalized(D, target, outer).has_value());
  const auto inner = undistortNormalized(D, target, target);
  ASSERT_TRUE(inner.has_value());
  EXPECT_LT(inner->x(), 0.816);
  EXPECT_NEAR(distortNormalized(D, *inner).x(), target.x(), 1e-12);
  EXPECT_FALSE(undistortNormalized(D, Vec2(std::nan(""), 0.0), Vec2(0.0, 0.0)).has_value());
}

TEST(CameraModel, NoDistortionIsTheIdentity) {
  const Distortion D;
  Mat2 J;
  EXPECT_EQ(distortNormalized(D, Vec2(0.3, -0.2), &J), Vec2(0.3, -0.2));
  EXPECT_EQ(J, Mat2::Identity());
  EXPECT_EQ(*undistortNormalized(D, Vec2(0.3, -0.2), Vec2(0.0, 0.0)), Vec2(0.3, -0.2));
}

TEST(CameraModel, DistortionModelNames) {
  EXPECT_EQ(distortionModelName(DistortionModel::kPlumbBob), "plumb_bob");
  EXPECT_EQ(distortionModelName(DistortionModel::kRationalPolynomial), "rational_polynomial");
  EXPECT_EQ(distortionModelFromName("plumb_bob"), DistortionModel::kPlumbBob);
  EXPECT_EQ(distortionModelFromName("rational_polynomial"), DistortionModel::kRationalPolynomial);
  EXPECT_EQ(distortionModelFromName("none"), DistortionModel::kNone);
  EXPECT_EQ(distortionModelFromName(""), DistortionModel::kNone);
  EXPECT_FALSE(distortionModelFromName("equidistant").has_value());
}

void expectInvalid(const CameraModel& camera, const std::string& field) {
  try {
    camera.validate();
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("CameraModel." + field + ":", 0), 0u) << e.what();
  }
}

TEST(CameraModel, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(testing::daVinciLeft().validate());
  EXPECT_NO_THROW(testing::hdRational().validate());
  CameraModel c = testing::daVinciLeft();
  c.width = 0;
  expectInvalid(c, "width");
  c = testing::daVinciLeft();
  c.height = -3;
  expectInvalid(c, "height");
  c = testing::daVinciLeft();
  c.K.fx = -1.0;
  expectInvalid(c, "K.fx");
  c = testing::daVinciLeft();
  c.K.fy = std::nan("");
  expectInvalid(c, "K.fy");
  c = testing::daVinciLeft();
  c.K.cx = INFINITY;
  expectInvalid(c, "K.cx");
  c = testing::daVinciLeft();
  c.D.k[2] = std::nan("");
  expectInvalid(c, "D.k[2]");
  c = testing::daVinciLeft();
  c.D.k[5] = 0.1;  // k4 belongs to the rational model only
  expectInvalid(c, "D.k[5]");
  c = testing::daVinciLeft();
  c.D.model = DistortionModel::kNone;
  expectInvalid(c, "D.k[0]");
}

}  // namespace
}  // namespace sarpd::camera

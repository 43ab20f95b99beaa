#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

std::vector<CameraModel> allCameras() {
  return {testing::daVinciLeft(), testing::daVinciRight(), testing::hdRational()};
}

void record(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, fmt::format("{:.3g}", value));
}

cv::Mat cvK(const Intrinsics& K) {
  return (cv::Mat_<double>(3, 3) << K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0);
}

cv::Mat cvD(const Distortion& D) {
  const int n = distortionCoefficientCount(D.model);
  cv::Mat m(1, n, CV_64F);
  for (int i = 0; i < n; ++i)
    m.at<double>(0, i) = D.k[static_cast<std::size_t>(i)];
  return m;
}

TEST(DistortionMaps, CanvasCoversTheWholeImageTightly) {
  const int margin = 2;
  for (const CameraModel& camera : allCameras()) {
    const PinholeCanvas canvas = pinholeCanvasCovering(camera, margin);
    EXPECT_EQ(canvas.K.fx, camera.K.fx);
    EXPECT_EQ(canvas.K.fy, camera.K.fy);
    // Barrel distortion: the pinhole view of the same rays is larger than the image.
    EXPECT_GT(canvas.width, camera.width);
    EXPECT_GT(canvas.height, camera.height);
    const DistortionMaps maps = computeDistortionMaps(camera, canvas);
    double min_x, max_x, min_y, max_y;
    cv::minMaxLoc(maps.map_x, &min_x, &max_x);
    cv::minMaxLoc(maps.map_y, &min_y, &max_y);
    // Every pixel lands at least `margin` inside the canvas; the slack of rounding the size up
    // (under a pixel) is split between both sides, so no side has more than half a pixel extra.
    const double tol = 1e-3;  // float maps
    EXPECT_GE(min_x, margin - tol);
    EXPECT_LE(min_x, margin + 0.5 + tol);
    EXPECT_GE(min_y, margin - tol);
    EXPECT_LE(min_y, margin + 0.5 + tol);
    EXPECT_LE(max_x, canvas.width - 1 - margin + tol);
    EXPECT_GE(max_x, canvas.width - 1 - margin - 0.5 - tol);
    EXPECT_LE(max_y, canvas.height - 1 - margin + tol);
    EXPECT_GE(max_y, canvas.height - 1 - margin - 0.5 - tol);
  }
}

TEST(DistortionMaps, PincushionNeedsASmallerCanvas) {
  CameraModel camera = testing::daVinciLeft();
  camera.D = Distortion::plumbBob(0.15, 0.0, 0.0, 0.0, 0.0);
  const PinholeCanvas canvas = pinholeCanvasCovering(camera, 0);
  EXPECT_LT(canvas.width, camera.width);
  EXPECT_LT(canvas.height, camera.height);
}

TEST(DistortionMaps, AgreeWithOpenCvUndistortPointsEverywhereInTheImage) {
  const cv::TermCriteria tight(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-14);
  for (const CameraModel& camera : allCameras()) {
    const PinholeCanvas canvas = pinholeCanvasCovering(camera);
    const DistortionMaps maps = computeDistortionMaps(camera, canvas);
    ASSERT_EQ(maps.map_x.type(), CV_32FC1);
    ASSERT_EQ(maps.map_x.size(), cv::Size(camera.width, camera.height));
    ASSERT_EQ(maps.map_y.size(), cv::Size(camera.width, camera.height));

    // Every pixel of the SD cameras; a 3-pixel grid plus the border rows and columns of the HD
    // one (OpenCV's 200-step reference costs seconds for all its 2 million pixels).
    const int step = camera.width > 1000 ? 3 : 1;
    const auto samples = [step](int size) {
      std::vector<int> s;
      for (int i = 0; i < size; i += step)
        s.push_back(i);
      if (s.back() != size - 1) s.push_back(size - 1);
      return s;
    };
    std::vector<cv::Point2d> pixels;
    for (const int v : samples(camera.height))
      for (const int u : samples(camera.width))
        pixels.emplace_back(u, v);
    std::vector<cv::Point2d> reference;
    cv::undistortPoints(pixels, reference, cvK(camera.K), cvD(camera.D), cv::noArray(),
                        cvK(canvas.K), tight);
    double worst = 0.0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const int u = static_cast<int>(pixels[i].x);
      const int v = static_cast<int>(pixels[i].y);
      const double dx = maps.map_x.at<float>(v, u) - reference[i].x;
      const double dy = maps.map_y.at<float>(v, u) - reference[i].y;
      worst = std::max(worst, std::hypot(dx, dy));
    }
    record(fmt::format("worst_px_{}x{}_fx{:.0f}", camera.width, camera.height, camera.K.fx), worst);
    EXPECT_LT(worst, 0.01) << camera.width << "x" << camera.height << " fx " << camera.K.fx;
  }
}

double bilinear(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double a = x - x0;
  const double b = y - y0;
  const auto at = [&](int yy, int xx) { return static_cast<double>(image.at<float>(yy, xx)); };
  return (1 - a) * (1 - b) * at(y0, x0) + a * (1 - b) * at(y0, x0 + 1) +
         (1 - a) * b * at(y0 + 1, x0) + a * b * at(y0 + 1, x0 + 1);
}

// A smooth pattern, so interpolation errors stay far below what a wrong map would cause.
double pattern(double u, double v) {
  return 128.0 + 100.0 * std::sin(u / 20.0) * std::cos(v / 17.0);
}

// Worst difference between the remapped render, sampled where the forward model sends a ray,
// and the pinhole render's value for that ray.
double worstPointwiseError(const CameraModel& camera, const DistortionMaps& maps) {
  cv::Mat pinhole(maps.canvas.height, maps.canvas.width, CV_32FC1);
  for (int v = 0; v < pinhole.rows; ++v)
    for (int u = 0; u < pinhole.cols; ++u)
      pinhole.at<float>(v, u) = static_cast<float>(pattern(u, v));
  const cv::Mat distorted = applyDistortionMaps(pinhole, maps);
  EXPECT_EQ(distorted.size(), cv::Size(camera.width, camera.height));

  std::mt19937 rng(11);
  double worst = 0.0;
  int checked = 0;
  while (checked < 3000) {
    const Vec2 xy = sarpd::testing::uniformVector(rng, 2, -0.8, 0.8);
    const std::optional<Vec2> uv = project(camera, Vec3(xy.x(), xy.y(), 1.0));
    if (!uv || uv->x() < 1.0 || uv->y() < 1.0 || uv->x() > camera.width - 2.0 ||
        uv->y() > camera.height - 2.0)
      continue;
    const Vec2 q = maps.canvas.K.toPixel(xy);
    worst =
        std::max(worst, std::abs(bilinear(distorted, uv->x(), uv->y()) - pattern(q.x(), q.y())));
    ++checked;
  }
  return worst;
}

TEST(DistortionMaps, RemappingAPinholeRenderMatchesPointwiseDistortion) {
  for (const CameraModel& camera : allCameras()) {
    const DistortionMaps maps = computeDistortionMaps(camera, pinholeCanvasCovering(camera));
    const double worst = worstPointwiseError(camera, maps);
    record(fmt::format("worst_grey_fx{:.0f}", camera.K.fx), worst);
    EXPECT_LT(worst, 0.3) << "grey levels (pattern amplitude 100), fx " << camera.K.fx;

    // The check can fail: maps of a slightly different lens (k1 off by 0.02) are far off.
    CameraModel other = camera;
    other.D.k[0] += 0.02;
    const DistortionMaps wrong = computeDistortionMaps(other, maps.canvas);
    EXPECT_GT(worstPointwiseError(camera, wrong), 10.0 * std::max(worst, 0.1));
  }
}

TEST(DistortionMaps, PixelsWithoutPreimageAreMarkedAndGetTheBorder) {
  // r_d = r (1 - 0.5 r^2) never exceeds 0.544; with fx = 400 the corners are at r_d = 1.15.
  CameraModel camera;
  camera.width = 720;
  camera.height = 576;
  camera.K = {400.0, 400.0, 359.5, 287.5};
  camera.D = Distortion::plumbBob(-0.5, 0.0, 0.0, 0.0, 0.0);
  EXPECT_THROW((void)pinholeCanvasCovering(camera), Error);
  const PinholeCanvas canvas{720, 576, camera.K};
  const DistortionMaps maps = computeDistortionMaps(camera, canvas);
  EXPECT_EQ(maps.map_x.at<float>(0, 0), -1.0f);
  EXPECT_EQ(maps.map_y.at<float>(575, 719), -1.0f);
  EXPECT_NEAR(maps.map_x.at<float>(287, 359), 359.0f, 1e-3f);  // centre: undistorted
  const cv::Mat pinhole(576, 720, CV_8UC1, cv::Scalar(200));
  const cv::Mat distorted = applyDistortionMaps(pinhole, maps, cv::INTER_LINEAR, cv::Scalar(7));
  EXPECT_EQ(distorted.at<std::uint8_t>(0, 0), 7);
  EXPECT_EQ(distorted.at<std::uint8_t>(287, 359), 200);
}

TEST(DistortionMaps, HdMapsAreCompleteAndTimed) {
  // The time is recorded, not asserted (shared machines, Debug builds); see docs/camera.md for
  // Release numbers.
  const CameraModel camera = testing::hdRational();
  const PinholeCanvas canvas = pinholeCanvasCovering(camera);
  const auto start = std::chrono::steady_clock::now();
  const DistortionMaps maps = computeDistortionMaps(camera, canvas);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  record("hd_maps_ms", ms);
  double min_x = 0.0;
  double min_y = 0.0;
  cv::minMaxLoc(maps.map_x, &min_x);
  cv::minMaxLoc(maps.map_y, &min_y);
  EXPECT_GE(min_x, 0.0);  // no pixel marked -1
  EXPECT_GE(min_y, 0.0);
}

TEST(DistortionMaps, BadArgumentsThrow) {
  const CameraModel camera = testing::daVinciLeft();
  EXPECT_THROW((void)pinholeCanvasCovering(camera, -1), Error);
  const DistortionMaps maps = computeDistortionMaps(camera, pinholeCanvasCovering(camera));
  EXPECT_THROW((void)applyDistortionMaps(cv::Mat(576, 720, CV_8UC3), maps), Error);
  EXPECT_THROW((void)computeDistortionMaps(camera, PinholeCanvas{0, 10, camera.K}), Error);
  CameraModel bad = camera;
  bad.K.fx = 0.0;
  EXPECT_THROW((void)computeDistortionMaps(bad, maps.canvas), Error);
}

}  // namespace
}  // namespace sarpd::camera

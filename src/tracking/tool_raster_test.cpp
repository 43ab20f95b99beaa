// The template rasteriser against projections computed independently: areas of projected boxes,
// the z-buffer's nearest part, the lens model's displacement near the image corner, and nothing
// drawn for what is behind the camera or out of view.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh.hpp>
#include <sarpd/tracking/tool_raster.hpp>

namespace sarpd::tracking {
namespace {

using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

camera::CameraModel pinhole() {
  camera::CameraModel c;
  c.width = 720;
  c.height = 576;
  c.K = {850.0, 850.0, 360.0, 288.0};
  return c;
}

camera::CameraModel barrel() {
  camera::CameraModel c = pinhole();
  c.D = camera::Distortion::plumbBob(-0.35, 0.25, 0.0, 0.0, 0.0);
  return c;
}

/// All links of an FK at the identity: the parts' link frames are the base frame.
kinematics::PsmFk identityFk() {
  kinematics::PsmFk fk;
  fk.T_base_link.fill(Pose::Identity());
  return fk;
}

render::ToolPartMesh boxPart(const std::string& name, const Vec3& lo, const Vec3& hi) {
  return {name, kinematics::PsmLink::kRoll, render::boxMesh(lo, hi), std::nullopt};
}

Pose at(const Vec3& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

/// Pixels inside the pinhole projection of the box's 8 corners (their convex hull), counted by
/// cv::fillConvexPoly: an independent answer for the rasteriser's coverage.
int hullPixels(const camera::CameraModel& cam, const Pose& T, const Vec3& lo, const Vec3& hi) {
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Vec3 p(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
    const auto uv = camera::project(cam, T * p);
    corners.emplace_back(static_cast<float>(uv->x()), static_cast<float>(uv->y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  return static_cast<int>(std::lround(cv::contourArea(hull)));
}

TEST(ToolRaster, CoverageOfABoxMatchesItsProjectedHull) {
  const Vec3 lo(-0.004, -0.003, -0.002);
  const Vec3 hi(0.005, 0.002, 0.003);
  const ToolRasterizer raster({boxPart("box", lo, hi)});
  for (const Vec3& t : {Vec3(0.0, 0.0, 0.08), Vec3(0.02, -0.01, 0.1), Vec3(-0.03, 0.02, 0.12)}) {
    Pose T = at(t);
    T.linear() = Eigen::AngleAxisd(0.6, Vec3(1.0, 0.5, 0.2).normalized()).toRotationMatrix();
    const ToolRaster r = raster.draw(pinhole(), T, identityFk());
    ASSERT_FALSE(r.roi.empty());
    const int drawn = cv::countNonZero(r.part);
    const int expected = hullPixels(pinhole(), T, lo, hi);
    EXPECT_NEAR(drawn, expected, 0.03 * expected + 20) << t.transpose();
    EXPECT_EQ(cv::countNonZero(r.shade), drawn);  // the shade is never 0 on the tool
  }
}

TEST(ToolRaster, TheNearerPartIsSeenWhereTheyOverlap) {
  // Two boxes on the optical axis, the second 2 cm nearer and listed last.
  const ToolRasterizer raster(
      {boxPart("far", Vec3(-0.01, -0.01, 0.02), Vec3(0.01, 0.01, 0.03)),
       boxPart("near", Vec3(-0.003, -0.003, 0.0), Vec3(0.003, 0.003, 0.004))});
  const ToolRaster r = raster.draw(pinhole(), at(Vec3(0.0, 0.0, 0.06)), identityFk());
  const cv::Point centre(360 - r.roi.x, 288 - r.roi.y);
  EXPECT_EQ(r.part.at<std::uint8_t>(centre), 2);
  EXPECT_EQ(r.part.at<std::uint8_t>(centre + cv::Point(0, 60)), 1);  // only the far one there
  // Listed the other way round, the near one still wins.
  const ToolRasterizer swapped(
      {boxPart("near", Vec3(-0.003, -0.003, 0.0), Vec3(0.003, 0.003, 0.004)),
       boxPart("far", Vec3(-0.01, -0.01, 0.02), Vec3(0.01, 0.01, 0.03))});
  const ToolRaster s = swapped.draw(pinhole(), at(Vec3(0.0, 0.0, 0.06)), identityFk());
  EXPECT_EQ(s.part.at<std::uint8_t>(cv::Point(360 - s.roi.x, 288 - s.roi.y)), 1);
}

TEST(ToolRaster, FollowsTheLensModelNearTheCorner) {
  // A small box far off axis: its centroid sits where the distorted projection puts its centre,
  // which is tens of pixels from where a pinhole would.
  const Vec3 centre(-0.045, -0.035, 0.1);
  const ToolRasterizer raster({boxPart("box", Vec3::Constant(-0.0008), Vec3::Constant(0.0008))});
  const ToolRaster r = raster.draw(barrel(), at(centre), identityFk());
  ASSERT_FALSE(r.roi.empty());
  const cv::Moments m = cv::moments(r.part, true);
  ASSERT_GT(m.m00, 10.0);
  const Vec2 centroid(r.roi.x + m.m10 / m.m00, r.roi.y + m.m01 / m.m00);
  const Vec2 distorted = *camera::project(barrel(), centre);
  const Vec2 pinhole_uv = *camera::project(pinhole(), centre);
  EXPECT_LT((centroid - distorted).norm(), 0.6);
  EXPECT_GT((pinhole_uv - distorted).norm(), 20.0);
}

TEST(ToolRaster, NothingBehindTheCameraOrOutOfView) {
  const ToolRasterizer raster({boxPart("box", Vec3::Constant(-0.002), Vec3::Constant(0.002))});
  EXPECT_TRUE(raster.draw(pinhole(), at(Vec3(0.0, 0.0, -0.05)), identityFk()).roi.empty());
  EXPECT_TRUE(raster.draw(pinhole(), at(Vec3(0.5, 0.0, 0.05)), identityFk()).roi.empty());
  // Partly out of view: clipped to the image.
  const ToolRaster r = raster.draw(pinhole(), at(Vec3(0.0205, 0.0, 0.05)), identityFk());
  ASSERT_FALSE(r.roi.empty());
  EXPECT_EQ(r.roi.x + r.roi.width, 720);
}

TEST(ToolRaster, MonotoneRadiusOfTheLens) {
  EXPECT_DOUBLE_EQ(monotoneRadius(camera::Distortion{}), 4.0);
  // r (1 + k1 r^2) with k1 < 0 stops growing at r = 1 / sqrt(-3 k1).
  const double k1 = -0.3;
  const double r = monotoneRadius(camera::Distortion::plumbBob(k1, 0.0, 0.0, 0.0, 0.0));
  EXPECT_NEAR(r, 1.0 / std::sqrt(-3.0 * k1), 2e-3);
}

TEST(ToolRaster, BadInputIsAnError) {
  EXPECT_THROW(ToolRasterizer({}), Error);
  render::ToolPartMesh broken = boxPart("box", Vec3::Constant(-0.002), Vec3::Constant(0.002));
  broken.mesh_link.indices.push_back(999);
  EXPECT_THROW(ToolRasterizer({broken}), Error);
  ToolRasterOptions options;
  options.near_m = 0.0;
  EXPECT_THROW(
      ToolRasterizer({boxPart("b", Vec3::Constant(-0.002), Vec3::Constant(0.002))}, options),
      Error);
  // A NaN pose draws nothing instead of throwing (a per-frame problem).
  Pose T = at(Vec3(0.0, 0.0, 0.05));
  T(0, 3) = std::nan("");
  const ToolRasterizer raster({boxPart("box", Vec3::Constant(-0.002), Vec3::Constant(0.002))});
  EXPECT_TRUE(raster.draw(pinhole(), T, identityFk()).roi.empty());
}

}  // namespace
}  // namespace sarpd::tracking

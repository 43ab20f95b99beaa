// The vertex warp's CPU pieces: projection and clamp, silhouette edges, outline segments, the
// view-aligned shaft. No GL (render_gl_test compares the warp with the map composite on screen).

#include "vertex_warp.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>

#include "mesh_test_util.hpp"
#include "silhouette_edges.hpp"
#include "view_aligned_cylinder.hpp"

namespace sarpd::render::detail {
namespace {

using camera::Vec2;
using camera::Vec3;

camera::CameraModel davinciLeft() {
  return camera::readOpenCvStereoCalibration(
             sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3)
      .left;
}

TEST(VertexWarp, ProjectsLikeTheCameraInsideTheClampAndOutwardBeyond) {
  const camera::CameraModel cam = davinciLeft();
  const camera::PinholeCanvas canvas = camera::pinholeCanvasCovering(cam, 4);
  const double r_max = warpClampRadius(cam, canvas);
  // The clamp lies beyond every image corner's undistorted radius.
  for (const Vec2& corner : {Vec2(0, 0), Vec2(cam.width - 1.0, 0), Vec2(0, cam.height - 1.0),
                             Vec2(cam.width - 1.0, cam.height - 1.0)}) {
    const Vec2 distorted = cam.K.toNormalized(corner);
    const auto xy = camera::undistortNormalized(cam.D, distorted, distorted);
    ASSERT_TRUE(xy.has_value());
    EXPECT_LT(xy->norm(), r_max);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng) * 0.1, u(rng) * 0.1, 0.05 + 0.1 * std::abs(u(rng)));
    const Vec2 warped = warpProject(cam, r_max, 0.002, p);
    if ((p.head<2>() / p.z()).norm() <= r_max) {
      ++inside;
      const auto expected = camera::project(cam, p);
      ASSERT_TRUE(expected.has_value());
      EXPECT_NEAR((warped - *expected).norm(), 0.0, 1e-9);
    } else {
      // Beyond the clamp: outside the image, and not folded back in.
      EXPECT_TRUE(warped.x() < 0 || warped.y() < 0 || warped.x() > cam.width ||
                  warped.y() > cam.height)
          << warped.transpose();
    }
  }
  EXPECT_GT(inside, 500);
  // Along a ray from the centre the pixel moves outward monotonically, far past the clamp.
  double last = 0.0;
  for (double r = 0.05; r < 6.0; r += 0.05) {
    const double d =
        (warpProject(cam, r_max, 0.002, Vec3(r, 0.3 * r, 1.0)) - Vec2(cam.K.cx, cam.K.cy)).norm();
    EXPECT_GT(d, last) << r;
    last = d;
  }
}

TEST(SilhouetteEdges, BoxFaceOnAndFromACorner) {
  const Mesh box = boxMesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const SilhouetteEdges edges(box);
  EXPECT_EQ(edges.edgeCount(), 18U);  // 12 box edges and 6 face diagonals
  std::vector<SilhouetteEdge> out;
  // Face-on to +x: the four edges of that face, each with the face's third corner inside.
  edges.silhouette(box.positions, Eigen::Vector3f(5.0F, 0.5F, 0.5F), out);
  ASSERT_EQ(out.size(), 4U);
  for (const SilhouetteEdge& e : out) {
    EXPECT_EQ(e.a.x(), 1.0F);
    EXPECT_EQ(e.b.x(), 1.0F);
    EXPECT_EQ(e.inside.x(), 1.0F);
    EXPECT_NE(e.inside, e.a);
    EXPECT_NE(e.inside, e.b);
  }
  // From a corner: the hexagon of six edges around the three faces that face it.
  out.clear();
  edges.silhouette(box.positions, Eigen::Vector3f(5.0F, 4.0F, 3.0F), out);
  EXPECT_EQ(out.size(), 6U);
  // The positions are read at call time: the box moved with the eye gives the same edges moved.
  std::vector<Eigen::Vector3f> moved = box.positions;
  for (auto& p : moved)
    p += Eigen::Vector3f(10.0F, 0.0F, 0.0F);
  std::vector<SilhouetteEdge> out_moved;
  edges.silhouette(moved, Eigen::Vector3f(15.0F, 4.0F, 3.0F), out_moved);
  ASSERT_EQ(out_moved.size(), out.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out_moved[i].a, out[i].a + Eigen::Vector3f(10.0F, 0.0F, 0.0F));
}

TEST(SilhouetteEdges, OpenMeshBorderFacingTheEye) {
  Mesh square;
  square.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.normals.assign(4, Eigen::Vector3f(0, 0, 1));
  square.indices = {0, 1, 2, 0, 2, 3};
  const SilhouetteEdges edges(square);
  std::vector<SilhouetteEdge> out;
  edges.silhouette(square.positions, Eigen::Vector3f(0.5F, 0.5F, 2.0F), out);
  EXPECT_EQ(out.size(), 4U);  // the border, not the diagonal
  out.clear();
  edges.silhouette(square.positions, Eigen::Vector3f(0.5F, 0.5F, -2.0F), out);
  EXPECT_EQ(out.size(), 0U);  // seen from behind: nothing faces the eye
}

TEST(OutlineSegments, LieJustOutsideThePartAndSkipWhatIsTooNear) {
  camera::CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  cam.K = {500.0, 500.0, 320.0, 240.0};
  const OutlineCamera oc{&cam, 10.0, 0.01};
  // A horizontal edge at v = 240 with the part below it (inside at larger v).
  const std::vector<SilhouetteEdge> edges{{Eigen::Vector3f(-0.1F, 0.0F, 1.0F),
                                           Eigen::Vector3f(0.1F, 0.0F, 1.0F),
                                           Eigen::Vector3f(0.0F, 0.1F, 1.0F)}};
  std::vector<OutlineVertex> lines;
  appendOutlineSegments(edges, geometry::Pose::Identity(), oc, 1.0, lines);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_NEAR(lines[0].v, 240.0 - 0.75, 1e-4);  // half a pixel plus a quarter, outward
  EXPECT_NEAR(lines[0].u, 270.0, 1e-4);
  EXPECT_NEAR(lines[1].u, 370.0, 1e-4);
  EXPECT_FLOAT_EQ(lines[0].z_m, 1.0F);
  std::vector<OutlineVertex> quads;
  appendOutlineSegments(edges, geometry::Pose::Identity(), oc, 2.0, quads);
  ASSERT_EQ(quads.size(), 6U);
  for (const OutlineVertex& q : quads) {
    EXPECT_GE(q.v, 240.0 - 1.25 - 1.0 - 1e-4);  // centred 1.25 px out, 2 px wide
    EXPECT_LE(q.v, 240.0 - 1.25 + 1.0 + 1e-4);
  }
  std::vector<OutlineVertex> none;
  appendOutlineSegments(edges, geometry::Pose(Eigen::Translation3d(0, 0, -0.995)), oc, 1.0, none);
  EXPECT_TRUE(none.empty());  // nearer than near_m
}

TEST(ViewAlignedCylinder, TwoVerticesSitOnTheTangentsForAnyEye) {
  const std::vector<double> rings{-0.3, -0.05, -0.01, 0.0};
  const ViewAlignedCylinder cylinder(0.004, rings, 6, 6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Mesh first = cylinder.meshFor(Eigen::Vector3d(1, 0, 0));
  test::expectGoodSolid(first);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d eye(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    if (std::hypot(eye.x(), eye.y()) < 0.005) continue;
    const Mesh m = cylinder.meshFor(eye);
    ASSERT_EQ(m.positions.size(), first.positions.size());
    ASSERT_EQ(m.indices, first.indices);
    // Profile vertices 0 and 6 of every ring: the ray from the eye grazes the cylinder there.
    for (const std::size_t k : {std::size_t{0}, std::size_t{6}}) {
      const Eigen::Vector3d p = m.positions[k].cast<double>();
      const Eigen::Vector3d n = m.normals[k].cast<double>();
      EXPECT_NEAR(n.dot((p - eye).normalized()), 0.0, 1e-5);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.004, 1e-7);
    }
    // The silhouette of the mesh: the two tangent lines along every band (and rims).
    std::vector<SilhouetteEdge> out;
    SilhouetteEdges(m).silhouette(m.positions, eye.cast<float>(), out);
    int along = 0;
    for (const SilhouetteEdge& e : out) {
      if (e.a.z() != e.b.z()) ++along;
    }
    EXPECT_EQ(along, 2 * 3) << eye.transpose();
  }
  EXPECT_THROW(ViewAlignedCylinder(0.0, rings), Error);
}

// A shaft pointing back past the eye is cut where it would come nearer than min_depth; the
// vertex count and indices stay, and a shaft wholly behind gives nothing.
TEST(ViewAlignedCylinder, CutShortOfTheNearPlane) {
  const std::vector<double> rings{-0.35, -0.2, -0.1, -0.05, -0.02, 0.0};
  const ViewAlignedCylinder cylinder(0.004, rings, 6, 6);
  const Mesh whole = cylinder.meshFor(Eigen::Vector3d(1, 0, 0));
  // The tip 5 cm in front of the eye, the axis (z) running back towards the eye at 60 degrees.
  // The cylinder runs along -z of its frame from the tip at 0: with its z axis pointing away
  // from the eye (forward and sideways), the shaft comes back towards and past the eye.
  geometry::Pose T_eye_cyl = geometry::Pose::Identity();
  T_eye_cyl.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.5, 0.0, 0.866))
          .toRotationMatrix();
  T_eye_cyl.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  const std::optional<Mesh> cut = cylinder.meshFor(T_eye_cyl, 0.003);
  ASSERT_TRUE(cut.has_value());
  ASSERT_EQ(cut->positions.size(), whole.positions.size());
  EXPECT_EQ(cut->indices, whole.indices);
  double nearest = 1e9;
  double farthest_z = 0.0;
  for (const Eigen::Vector3f& p : cut->positions) {
    nearest = std::min(nearest, (T_eye_cyl * p.cast<double>()).z());
    farthest_z = std::min(farthest_z, static_cast<double>(p.z()));
  }
  EXPECT_GE(nearest, 0.003 - 1e-9);
  EXPECT_LT(nearest, 0.0031);          // cut at the limit, not before
  EXPECT_GT(farthest_z, -0.35 + 0.1);  // the proximal end is gone
  // Moved so that the whole shaft lies behind the eye.
  T_eye_cyl.translation() = Eigen::Vector3d(0.0, 0.0, -0.01);
  EXPECT_FALSE(cylinder.meshFor(T_eye_cyl, 0.003).has_value());
}

}  // namespace
}  // namespace sarpd::render::detail

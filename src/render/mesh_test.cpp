#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh.hpp>

#include "mesh_test_util.hpp"

namespace sarpd::render {
namespace {

using test::expectBounds;
using test::expectGoodSolid;

constexpr double kPi = std::numbers::pi;

// The tetrahedron (0, e_x, e_y, e_z) wound outward by hand; volume 1/6.
Mesh unitTetrahedron() {
  Mesh m;
  m.positions = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0),
                 Eigen::Vector3f(0, 0, 1)};
  // Smooth normals: away from the centroid.
  for (const Eigen::Vector3f& p : m.positions) {
    m.normals.push_back((p - Eigen::Vector3f::Constant(0.25F)).normalized());
  }
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

TEST(Mesh, EmptyAndCounts) {
  Mesh m;
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.triangleCount(), 0U);
  m = unitTetrahedron();
  EXPECT_FALSE(m.empty());
  EXPECT_EQ(m.triangleCount(), 4U);
  EXPECT_NO_THROW(m.validate());
}

TEST(Mesh, ValidateNamesTheProblem) {
  const auto message = [](const Mesh& m) -> std::string {
    try {
      m.validate();
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  Mesh m = unitTetrahedron();
  m.normals.pop_back();
  EXPECT_NE(message(m).find("Mesh.normals"), std::string::npos) << message(m);
  m = unitTetrahedron();
  m.indices.push_back(0);
  EXPECT_NE(message(m).find("Mesh.indices"), std::string::npos) << message(m);
  m = unitTetrahedron();
  m.indices[7] = 4;
  EXPECT_NE(message(m).find("indices[7]"), std::string::npos) << message(m);
  m = unitTetrahedron();
  m.positions[2].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(message(m).find("positions[2]"), std::string::npos) << message(m);
  m = unitTetrahedron();
  m.normals[1] *= 2.0F;
  EXPECT_NE(message(m).find("normals[1]"), std::string::npos) << message(m);
}

TEST(Mesh, SignedVolumeAndClosedOnAHandMadeTetrahedron) {
  Mesh m = unitTetrahedron();
  EXPECT_NEAR(signedVolume(m), 1.0 / 6.0, 1e-7);
  EXPECT_TRUE(isClosed(m));
  EXPECT_EQ(test::trianglesAgainstNormals(m), 0U);
  Mesh flipped_one = m;
  std::swap(flipped_one.indices[1], flipped_one.indices[2]);
  EXPECT_FALSE(isClosed(flipped_one));  // inconsistent winding
  EXPECT_EQ(test::trianglesAgainstNormals(flipped_one), 1U);
  Mesh inside_out = m;
  for (std::size_t t = 0; t < inside_out.indices.size(); t += 3) {
    std::swap(inside_out.indices[t + 1], inside_out.indices[t + 2]);
  }
  EXPECT_TRUE(isClosed(inside_out));  // closed and consistent, but facing in
  EXPECT_NEAR(signedVolume(inside_out), -1.0 / 6.0, 1e-7);
  Mesh open = m;
  open.indices.resize(9);
  EXPECT_FALSE(isClosed(open));
  EXPECT_FALSE(isClosed(Mesh{}));
}

TEST(Mesh, TransformedMatchesThePoseAppliedPerPoint) {
  const Mesh m = unitTetrahedron();
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Mesh out = transformed(m, T);
  ASSERT_EQ(out.positions.size(), m.positions.size());
  EXPECT_EQ(out.indices, m.indices);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Eigen::Vector3d p = T * m.positions[i].cast<double>();
    const Eigen::Vector3d n = T.linear() * m.normals[i].cast<double>();
    EXPECT_LT((out.positions[i].cast<double>() - p).norm(), 1e-6);
    EXPECT_LT((out.normals[i].cast<double>() - n).norm(), 1e-6);
  }
  EXPECT_NEAR(signedVolume(out), 1.0 / 6.0, 1e-6);  // rigid: volume and winding kept
}

TEST(Mesh, AppendShiftsIndices) {
  Mesh a = unitTetrahedron();
  geometry::Pose T = geometry::Pose::Identity();
  T.translation() = Eigen::Vector3d(5, 0, 0);
  const Mesh b = transformed(unitTetrahedron(), T);
  append(a, b);
  EXPECT_EQ(a.positions.size(), 8U);
  EXPECT_EQ(a.triangleCount(), 8U);
  EXPECT_NO_THROW(a.validate());
  EXPECT_EQ(a.indices[12], 4U);  // b's first triangle (0, 2, 1) now starts at vertex 4
  EXPECT_EQ(a.indices[13], 6U);
  EXPECT_TRUE(isClosed(a));
  EXPECT_NEAR(signedVolume(a), 2.0 / 6.0, 1e-6);
  expectBounds(a, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6, 1, 1));
}

TEST(Mesh, BoundsOfNothingAreZero) {
  const auto [lo, hi] = bounds(Mesh{});
  EXPECT_EQ(lo, Eigen::Vector3f::Zero());
  EXPECT_EQ(hi, Eigen::Vector3f::Zero());
}

TEST(Mesh, CylinderVolumeIsThePolygonPrismAndNearPiR2H) {
  const double r = 0.004;
  const double h = 0.35;
  for (const int n : {8, 24, 64}) {
    SCOPED_TRACE(n);
    const Mesh m = cylinderMesh(r, -h, 0.0, n);
    expectGoodSolid(m);
    EXPECT_EQ(test::normalsPointingIn(m, Eigen::Vector3f(0, 0, static_cast<float>(-h / 2))), 0U);
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(4 * n - 4));
    // The inscribed n-gon has area n/2 r^2 sin(2 pi / n).
    const double polygon = 0.5 * n * r * r * std::sin(2.0 * kPi / n) * h;
    EXPECT_NEAR(signedVolume(m), polygon, 1e-6 * polygon);
    expectBounds(m, Eigen::Vector3d(-r, -r, -h), Eigen::Vector3d(r, r, 0.0));
  }
  EXPECT_NEAR(signedVolume(cylinderMesh(r, -h, 0.0, 64)), kPi * r * r * h, 0.01 * kPi * r * r * h);
}

TEST(Mesh, RectangleFacesPlusZ) {
  const Mesh m = rectangleMesh(0.09, 0.035);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.triangleCount(), 2U);
  test::expectBounds(m, Eigen::Vector3d(-0.045, -0.0175, 0.0), Eigen::Vector3d(0.045, 0.0175, 0.0));
  EXPECT_EQ(test::trianglesAgainstNormals(m), 0U);  // wound counter-clockwise seen from +z
  EXPECT_THROW((void)rectangleMesh(0.0, 1.0), Error);
  EXPECT_THROW((void)rectangleMesh(1.0, std::nan("")), Error);
}

TEST(Mesh, BoxAndHexahedron) {
  const Eigen::Vector3d lo(-1, -2, -3);
  const Eigen::Vector3d hi(4, 5, 6);
  const Mesh box = boxMesh(lo, hi);
  expectGoodSolid(box);
  EXPECT_EQ(box.triangleCount(), 12U);
  EXPECT_EQ(test::normalsPointingIn(box, Eigen::Vector3f(1.5F, 1.5F, 1.5F)), 0U);
  EXPECT_NEAR(signedVolume(box), 5.0 * 7.0 * 9.0, 1e-4);
  expectBounds(box, lo, hi, 1e-6);
  // Corners given in the mirrored order still come out wound outward.
  std::array<Eigen::Vector3d, 8> c;
  c[0] = {0, 0, 0};
  c[1] = {0, 1, 0};
  c[2] = {1, 1, 0};
  c[3] = {1, 0, 0};
  for (std::size_t i = 0; i < 4; ++i)
    c[i + 4] = c[i] + Eigen::Vector3d(0, 0, 2);
  const Mesh hex = hexahedronMesh(c);
  expectGoodSolid(hex);
  EXPECT_NEAR(signedVolume(hex), 2.0, 1e-6);
}

TEST(Mesh, PrismAcceptsEitherZOrder) {
  const Mesh m = cylinderMesh(1.0, 2.0, -1.0, 16);
  expectGoodSolid(m);
  expectBounds(m, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 2), 1e-6);
}

TEST(Mesh, PrismRingsSplitTheSidesOnly) {
  const std::vector<double> rings{-0.3, -0.1, -0.02, 0.0};
  const Mesh m = cylinderMesh(0.004, rings, 24);
  expectGoodSolid(m);
  // Three bands of 2 * 24 triangles, two caps of 22.
  EXPECT_EQ(m.triangleCount(), 3U * 48U + 2U * 22U);
  EXPECT_NEAR(signedVolume(m), signedVolume(cylinderMesh(0.004, -0.3, 0.0, 24)), 1e-12);
  const std::vector<double> decreasing{0.0, -0.1};
  EXPECT_THROW((void)cylinderMesh(0.004, decreasing, 24), Error);
  const std::vector<double> one{0.0};
  EXPECT_THROW((void)cylinderMesh(0.004, one, 24), Error);
}

TEST(Mesh, HexahedronStripsKeepTheSolid) {
  const Mesh one = boxMesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.003, 0.001, 0.01));
  std::array<Eigen::Vector3d, 8> c;
  c[0] = {0, 0, 0};
  c[1] = {0.003, 0, 0};
  c[2] = {0.003, 0.001, 0};
  c[3] = {0, 0.001, 0};
  for (std::size_t i = 0; i < 4; ++i)
    c[i + 4] = c[i] + Eigen::Vector3d(0, 0, 0.01);
  const Mesh four = hexahedronMesh(c, 4);
  expectGoodSolid(four);
  EXPECT_EQ(four.triangleCount(), 2U * 2U + 4U * 4U * 2U);
  EXPECT_NEAR(signedVolume(four), signedVolume(one), 1e-15);
  // No strip longer than a quarter of the side.
  for (std::size_t t = 0; t < four.indices.size(); t += 3) {
    const double dz =
        std::abs(four.positions[four.indices[t]].z() - four.positions[four.indices[t + 1]].z());
    EXPECT_LE(dz, 0.0025 + 1e-9);
  }
  EXPECT_THROW((void)hexahedronMesh(c, 0), Error);
}

}  // namespace
}  // namespace sarpd::render

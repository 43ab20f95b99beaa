// The silhouette lines of a cylinder: the ray from the eye to each tangent point grazes the
// surface (it is perpendicular to the surface normal there), over random eyes and radii.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>

namespace sarpd::geometry {
namespace {

TEST(CylinderTangents, TheRaysGrazeTheSurface) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::uniform_real_distribution<double> r(0.001, 0.01);
  int tested = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 eye(u(rng), u(rng), u(rng));
    const double radius = r(rng);
    const auto t = cylinderTangents(eye, radius);
    if (!t) {
      EXPECT_LE(std::hypot(eye.x(), eye.y()), radius);
      continue;
    }
    ++tested;
    EXPECT_GT(t->beta, 0.0);
    EXPECT_LT(t->beta, 0.5 * M_PI);
    for (const int side : {-1, 1}) {
      const Vec3 p = cylinderTangentPoint(*t, radius, u(rng), side);
      EXPECT_NEAR(p.head<2>().norm(), radius, 1e-12);
      const Vec3 normal(p.x(), p.y(), 0.0);
      EXPECT_NEAR((p - eye).normalized().dot(normal.normalized()), 0.0, 1e-9);
    }
    // The two lines are on either side of the eye's direction.
    const Vec3 a = cylinderTangentPoint(*t, radius, 0.0, -1);
    const Vec3 b = cylinderTangentPoint(*t, radius, 0.0, 1);
    const Vec3 e(eye.x(), eye.y(), 0.0);
    EXPECT_LT(e.cross(a).z() * e.cross(b).z(), 0.0);
  }
  EXPECT_GT(tested, 900);
}

TEST(CylinderTangents, NoneNearTheAxisAndChecked) {
  EXPECT_FALSE(cylinderTangents(Vec3(0.0, 0.0, 1.0), 0.004).has_value());
  EXPECT_FALSE(cylinderTangents(Vec3(0.0041, 0.0, 1.0), 0.004, 1.05).has_value());
  EXPECT_TRUE(cylinderTangents(Vec3(0.0041, 0.0, 1.0), 0.004).has_value());
  EXPECT_THROW((void)cylinderTangents(Vec3(1.0, 0.0, 0.0), 0.0), Error);
  EXPECT_THROW((void)cylinderTangents(Vec3(1.0, 0.0, 0.0), 0.004, 0.5), Error);
}

}  // namespace
}  // namespace sarpd::geometry

#pragma once

// Checks shared by the render mesh tests (test-only, header-only).

#include <cstddef>

#include <gtest/gtest.h>

#include <sarpd/render/mesh.hpp>

namespace sarpd::render::test {

/// Triangles whose winding (geometric normal, counter-clockwise) disagrees with one of their
/// vertex normals.
inline std::size_t trianglesAgainstNormals(const Mesh& m) {
  std::size_t bad = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3f& a = m.positions[m.indices[t]];
    const Eigen::Vector3f& b = m.positions[m.indices[t + 1]];
    const Eigen::Vector3f& c = m.positions[m.indices[t + 2]];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    for (std::size_t k = 0; k < 3; ++k) {
      if (face.dot(m.normals[m.indices[t + k]]) <= 0.0F) {
        ++bad;
        break;
      }
    }
  }
  return bad;
}

/// Vertices of a convex solid whose normal points towards `inside` rather than away from it.
inline std::size_t normalsPointingIn(const Mesh& m, const Eigen::Vector3f& inside) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (m.normals[i].dot(m.positions[i] - inside) <= 0.0F) ++bad;
  }
  return bad;
}

/// validate() passes, the surface is closed and wound outward, normals agree with the winding.
inline void expectGoodSolid(const Mesh& m) {
  EXPECT_NO_THROW(m.validate());
  EXPECT_FALSE(m.empty());
  EXPECT_TRUE(isClosed(m));
  EXPECT_GT(signedVolume(m), 0.0);
  EXPECT_EQ(trianglesAgainstNormals(m), 0U);
}

/// Bounds equal to the expected ones within `tol` metres.
inline void expectBounds(const Mesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         double tol = 1e-7) {
  const auto [min, max] = bounds(m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(min[i], lo[i], tol) << "min axis " << i;
    EXPECT_NEAR(max[i], hi[i], tol) << "max axis " << i;
  }
}

}  // namespace sarpd::render::test

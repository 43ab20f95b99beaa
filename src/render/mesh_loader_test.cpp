#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh_loader.hpp>

#include "mesh_test_util.hpp"

namespace sarpd::render {
namespace {

using test::expectBounds;
using test::expectGoodSolid;

std::filesystem::path fixture(const std::string& name) {
  return sarpd::shippedDataDir() / "meshes" / name;
}

// The message of the sarpd::Error that loading `file` throws, or "" when it throws none.
std::string loadError(const std::filesystem::path& file, double scale = 1.0) {
  try {
    (void)loadMesh(file, scale);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MeshLoader, AsciiStlBoxInMillimetres) {
  const Mesh m = loadMesh(fixture("box_10x20x30_mm_ascii.stl"), 0.001);
  EXPECT_EQ(m.triangleCount(), 12U);
  expectGoodSolid(m);
  expectBounds(m, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_NEAR(signedVolume(m), 0.01 * 0.02 * 0.03, 1e-11);
}

TEST(MeshLoader, BinaryStlBoxAndScale) {
  const Mesh mm = loadMesh(fixture("box_10x20x30_mm_centred_binary.stl"));
  EXPECT_EQ(mm.triangleCount(), 12U);
  expectGoodSolid(mm);
  expectBounds(mm, Eigen::Vector3d(-5, -10, -15), Eigen::Vector3d(5, 10, 15), 1e-5);
  const Mesh m = loadMesh(fixture("box_10x20x30_mm_centred_binary.stl"), 0.001);
  expectBounds(m, Eigen::Vector3d(-0.005, -0.01, -0.015), Eigen::Vector3d(0.005, 0.01, 0.015));
  EXPECT_NEAR(signedVolume(m), 6e-6, 1e-11);
}

TEST(MeshLoader, ObjQuadsAreTriangulatedObjectsMergedNormalsGenerated) {
  const Mesh m = loadMesh(fixture("two_objects.obj"));
  EXPECT_EQ(m.triangleCount(), 12U + 4U);  // 6 quads and a tetrahedron
  EXPECT_NO_THROW(m.validate());
  EXPECT_TRUE(isClosed(m));
  EXPECT_NEAR(signedVolume(m), 0.01 * 0.02 * 0.03 + 0.01 * 0.01 * 0.01 / 6.0, 1e-12);
  expectBounds(m, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.03, 0.02, 0.03));
}

TEST(MeshLoader, DaeNodeTransformIsApplied) {
  const Mesh m = loadMesh(fixture("tetrahedron_translated.dae"), 2.0);
  EXPECT_EQ(m.triangleCount(), 4U);
  // Not expectGoodSolid: smoothed normals at a tetrahedron's corners may face away from one of
  // the three faces they average, which is no fault of the winding.
  EXPECT_NO_THROW(m.validate());
  EXPECT_TRUE(isClosed(m));
  // Scale applies after the file's own transforms: (0.1, 0.2, 0.3) + [0, 0.01] per axis, times 2.
  expectBounds(m, Eigen::Vector3d(0.2, 0.4, 0.6), Eigen::Vector3d(0.22, 0.42, 0.62), 1e-6);
  EXPECT_NEAR(signedVolume(m), 8.0 * 1e-6 / 6.0, 1e-10);
}

TEST(MeshLoader, BadFilesThrowNamingTheFile) {
  for (const char* name : {"does_not_exist.stl", "corrupt_truncated_binary.stl",
                           "corrupt_garbage.stl", "empty.stl", "no_triangles.obj"}) {
    SCOPED_TRACE(name);
    const std::string message = loadError(fixture(name));
    EXPECT_NE(message.find(fixture(name).string()), std::string::npos) << message;
  }
  EXPECT_NE(loadError(fixture("no_triangles.obj")).find("no triangles"), std::string::npos);
  EXPECT_NE(loadError(fixture("does_not_exist.stl")).find("no such file"), std::string::npos);
  EXPECT_NE(loadError(fixture(".")).find("no such file"), std::string::npos);  // a directory
}

TEST(MeshLoader, BadScaleThrows) {
  for (const double scale : {0.0, -1.0}) {
    const std::string message = loadError(fixture("two_objects.obj"), scale);
    EXPECT_NE(message.find("scale"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace sarpd::render

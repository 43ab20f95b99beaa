#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/scene_meshes.hpp>
#include <sarpd/testing/errors.hpp>

#include "mesh_test_util.hpp"

namespace sarpd::render {
namespace {

using test::expectBounds;
using test::expectGoodSolid;

constexpr double kPi = std::numbers::pi;

using sarpd::testing::errorOf;

TEST(SceneMeshes, PegBoardOptionsValidateNamesTheField) {
  EXPECT_NO_THROW(PegBoardOptions{}.validate());
  const auto field_error = [&](auto change) {
    PegBoardOptions o;
    change(o);
    return errorOf([&] { o.validate(); });
  };
  EXPECT_NE(field_error([](PegBoardOptions& o) { o.width = 0.0; }).find("PegBoardOptions.width"),
            std::string::npos);
  EXPECT_NE(field_error([](PegBoardOptions& o) { o.thickness = -1.0; }).find("thickness"),
            std::string::npos);
  EXPECT_NE(field_error([](PegBoardOptions& o) { o.pegs_y = 0; }).find("pegs_y"),
            std::string::npos);
  // 5 pegs 3 cm apart span 12.3 cm: more than the 12 cm board.
  EXPECT_NE(field_error([](PegBoardOptions& o) { o.pegs_x = 5; }).find("pegs_x"),
            std::string::npos);
  EXPECT_NE(field_error([](PegBoardOptions& o) { o.peg_radius = 0.02; }).find("peg_spacing"),
            std::string::npos);
}

TEST(SceneMeshes, BoardPlateTopAtZeroCentred) {
  const PegBoardOptions o;
  const Mesh board = pegBoardMesh(o);
  expectGoodSolid(board);
  expectBounds(board, Eigen::Vector3d(-0.06, -0.04, -0.006), Eigen::Vector3d(0.06, 0.04, 0.0));
  EXPECT_NEAR(signedVolume(board), 0.12 * 0.08 * 0.006, 1e-10);
}

TEST(SceneMeshes, PegPositionsAreACentredGrid) {
  const std::vector<Eigen::Vector3d> pegs = pegPositions(PegBoardOptions{});
  ASSERT_EQ(pegs.size(), 6U);
  // 3 x 2 pegs 3 cm apart, x fastest.
  const double expected[6][2] = {{-0.03, -0.015}, {0.0, -0.015}, {0.03, -0.015},
                                 {-0.03, 0.015},  {0.0, 0.015},  {0.03, 0.015}};
  for (std::size_t i = 0; i < pegs.size(); ++i) {
    EXPECT_NEAR(pegs[i].x(), expected[i][0], 1e-12);
    EXPECT_NEAR(pegs[i].y(), expected[i][1], 1e-12);
    EXPECT_EQ(pegs[i].z(), 0.0);
  }
  PegBoardOptions one;
  one.pegs_x = 1;
  one.pegs_y = 1;
  ASSERT_EQ(pegPositions(one).size(), 1U);
  EXPECT_EQ(pegPositions(one)[0], Eigen::Vector3d::Zero());
}

TEST(SceneMeshes, PegIsACylinderStandingOnZeroZ) {
  const Mesh peg = pegMesh(0.0015, 0.025);
  expectGoodSolid(peg);
  expectBounds(peg, Eigen::Vector3d(-0.0015, -0.0015, 0.0), Eigen::Vector3d(0.0015, 0.0015, 0.025));
  const double cylinder = kPi * 0.0015 * 0.0015 * 0.025;
  EXPECT_NEAR(signedVolume(peg), cylinder, 0.02 * cylinder);
  EXPECT_NEAR(signedVolume(pegMesh(0.0015, 0.025, 64)), cylinder, 0.01 * cylinder);
  EXPECT_NE(errorOf([] { (void)pegMesh(0.001, 0.0); }).find("height"), std::string::npos);
  EXPECT_NE(errorOf([] { (void)pegMesh(0.001, 0.01, 2); }).find("segments"), std::string::npos);
}

TEST(SceneMeshes, RingIsATorusAboutZ) {
  const double R = 0.006;
  const double r = 0.001;
  const Mesh ring = ringMesh(R, r);
  expectGoodSolid(ring);
  EXPECT_EQ(ring.triangleCount(), 2U * 32U * 12U);
  expectBounds(ring, Eigen::Vector3d(-R - r, -R - r, -r), Eigen::Vector3d(R + r, R + r, r));
  // Every vertex lies at r from the core circle, its normal pointing away from it.
  for (std::size_t i = 0; i < ring.positions.size(); ++i) {
    const Eigen::Vector3d p = ring.positions[i].cast<double>();
    const Eigen::Vector3d core = R * Eigen::Vector3d(p.x(), p.y(), 0.0).normalized();
    EXPECT_NEAR((p - core).norm(), r, 1e-8);
    EXPECT_GT(ring.normals[i].cast<double>().dot(p - core), 0.99 * r);
  }
  const double torus = 2.0 * kPi * kPi * R * r * r;      // Pappus
  EXPECT_NEAR(signedVolume(ring), torus, 0.06 * torus);  // 12 around the tube: -5 %
  EXPECT_NEAR(signedVolume(ringMesh(R, r, 128, 64)), torus, 0.01 * torus);
  EXPECT_NE(errorOf([] { (void)ringMesh(0.001, 0.002); }).find("minor_radius"), std::string::npos);
  EXPECT_NE(errorOf([] { (void)ringMesh(0.006, 0.001, 2, 12); }).find("major_segments"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::render

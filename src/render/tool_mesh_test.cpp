#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/testing/errors.hpp>

#include "mesh_test_util.hpp"

namespace sarpd::render {
namespace {

using kinematics::ClevisShape;
using kinematics::JawShape;
using kinematics::PsmLink;
using kinematics::ShaftShape;
using test::expectBounds;
using test::expectGoodSolid;

constexpr double kPi = std::numbers::pi;

using sarpd::testing::errorOf;

TEST(ToolMesh, OptionsValidate) {
  EXPECT_NO_THROW(ToolMeshOptions{}.validate());
  for (const int n : {0, 7, 2000}) {
    const std::string message = errorOf([n] { ToolMeshOptions{n}.validate(); });
    EXPECT_NE(message.find("ToolMeshOptions.radial_segments"), std::string::npos) << message;
  }
  const kinematics::ToolGeometry g = kinematics::builtinTool("LND400006").geometry;
  EXPECT_THROW((void)buildToolMeshes(g, ToolMeshOptions{3}), Error);
}

TEST(ToolMesh, ShaftIsACappedCylinder) {
  const ShaftShape shaft{0.004, 0.35, 0.001};
  const Mesh coarse = shaftMesh(shaft, 24);
  expectGoodSolid(coarse);
  expectBounds(coarse, Eigen::Vector3d(-0.004, -0.004, 0.001 - 0.35),
               Eigen::Vector3d(0.004, 0.004, 0.001));
  const double cylinder = kPi * 0.004 * 0.004 * 0.35;
  EXPECT_NEAR(signedVolume(coarse), cylinder, 0.02 * cylinder);
  EXPECT_NEAR(signedVolume(shaftMesh(shaft, 64)), cylinder, 0.01 * cylinder);
  EXPECT_NE(errorOf([] {
              (void)shaftMesh(ShaftShape{0.0, 0.3, 0.0}, 24);
            }).find("ShaftShape.radius"),
            std::string::npos);
}

TEST(ToolMesh, ClevisIsABlockWithRoundedEdges) {
  const ClevisShape clevis;  // x from -2.5 mm to 10.6 mm, 6.8 mm along y, 7.5 mm along z
  const Mesh m = clevisMesh(clevis, 24);
  expectGoodSolid(m);
  expectBounds(m,
               Eigen::Vector3d(clevis.x_begin, -0.5 * clevis.width_yaw, -0.5 * clevis.width_pitch),
               Eigen::Vector3d(clevis.x_end, 0.5 * clevis.width_yaw, 0.5 * clevis.width_pitch));
  // Rounded rectangle: the full rectangle less the four corner squares' parts outside their arcs.
  const double r = clevisEdgeRadius(clevis);
  EXPECT_NEAR(r, 0.25 * 0.0068, 1e-12);
  const double volume = (clevis.width_yaw * clevis.width_pitch - (4.0 - kPi) * r * r) *
                        (clevis.x_end - clevis.x_begin);
  EXPECT_NEAR(signedVolume(m), volume, 0.01 * volume);
  // The flat faces stay flat: the vertex at the middle of the +y face has normal +y.
  bool found_flat_y = false;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (std::abs(m.positions[i].y() - 0.5F * static_cast<float>(clevis.width_yaw)) < 1e-7F &&
        m.normals[i].y() > 0.999F) {
      found_flat_y = true;
    }
  }
  EXPECT_TRUE(found_flat_y);
}

TEST(ToolMesh, JawIsATaperedWedgeOnItsSide) {
  for (const double side : {1.0, -1.0}) {
    SCOPED_TRACE(side);
    const JawShape jaw{0.0102, 0.003, 0.0015, 0.0013, side};
    const Mesh m = jawMesh(jaw);
    expectGoodSolid(m);
    EXPECT_EQ(m.triangleCount(), 12U);
    const double y0 = side > 0 ? 0.0 : -0.0013;
    expectBounds(m, Eigen::Vector3d(-0.0015, y0, 0.0),
                 Eigen::Vector3d(0.0015, y0 + 0.0013, 0.0102));
    // A trapezoid (widths 3 and 1.5 mm over 10.2 mm) times the thickness.
    const double volume = 0.5 * (0.003 + 0.0015) * 0.0102 * 0.0013;
    EXPECT_NEAR(signedVolume(m), volume, 1e-6 * volume);
    // The tip is tip_width wide: every vertex at z = length has |x| = tip_width / 2.
    for (const Eigen::Vector3f& p : m.positions) {
      if (p.z() > 0.0102F - 1e-7F) {
        EXPECT_NEAR(std::abs(p.x()), 0.00075, 1e-7);
      }
    }
  }
  EXPECT_NE(errorOf([] {
              (void)jawMesh(JawShape{0.01, 0.003, 0.001, 0.0, 1.0});
            }).find("JawShape.thickness"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              (void)jawMesh(JawShape{0.01, 0.003, 0.001, 0.001, 0.5});
            }).find("JawShape.side"),
            std::string::npos);
}

TEST(ToolMesh, EveryBuiltinToolHasOneGoodMeshPerPartOnItsLink) {
  for (const std::string& name : kinematics::builtinToolNames()) {
    SCOPED_TRACE(name);
    const kinematics::ToolDefinition tool = kinematics::builtinTool(name);
    const std::vector<ToolPartMesh> parts = buildToolMeshes(tool.geometry);
    ASSERT_EQ(parts.size(), tool.geometry.parts.size());
    ASSERT_EQ(parts.size(), 4U);  // shaft, clevis, two jaws
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const kinematics::ToolPart& part = tool.geometry.parts[i];
      SCOPED_TRACE(part.name);
      EXPECT_EQ(parts[i].name, part.name);
      EXPECT_EQ(parts[i].link, part.link);
      expectGoodSolid(parts[i].mesh_link);
    }
    const auto link_of = [&](const std::string& part) {
      for (const ToolPartMesh& p : parts) {
        if (p.name == part) return p.link;
      }
      ADD_FAILURE() << "no part " << part;
      return PsmLink::kTip;
    };
    EXPECT_EQ(link_of("shaft"), PsmLink::kRoll);
    EXPECT_EQ(link_of("clevis"), PsmLink::kWristPitch);
    EXPECT_EQ(link_of("jaw_1"), PsmLink::kJaw1);
    EXPECT_EQ(link_of("jaw_2"), PsmLink::kJaw2);
    for (const ToolPartMesh& p : parts) {
      const auto [lo, hi] = bounds(p.mesh_link);
      if (p.name == "shaft") {  // 8 mm instruments
        EXPECT_NEAR(lo.x(), -0.004, 1e-7);
        EXPECT_NEAR(hi.x(), 0.004, 1e-7);
        EXPECT_NEAR(lo.y(), -0.004, 1e-7);
        EXPECT_NEAR(hi.y(), 0.004, 1e-7);
        EXPECT_LT(lo.z(), -0.1F);  // the tube runs up the shaft along -z
        EXPECT_NEAR(hi.z(), 0.0, 1e-7);
      } else if (p.name.starts_with("jaw")) {
        EXPECT_NEAR(lo.z(), 0.0, 1e-7);
        EXPECT_NEAR(hi.z(), tool.jaw_length, 1e-7);
        // jaw_1 lies at y >= 0 and jaw_2 at y <= 0, so the closed jaws meet at y = 0.
        if (p.name == "jaw_1") {
          EXPECT_NEAR(lo.y(), 0.0, 1e-7);
        } else {
          EXPECT_NEAR(hi.y(), 0.0, 1e-7);
        }
      } else {
        // The clevis reaches from behind the pitch axis to past the yaw axis at x = a6.
        EXPECT_LT(lo.x(), 0.0F);
        EXPECT_GT(hi.x(), tool.joints[2].a);
      }
    }
  }
}

TEST(ToolMesh, MeshRefIsLoadedScaledAndPlaced) {
  kinematics::ToolGeometry g = kinematics::builtinTool("LND400006").geometry;
  kinematics::MeshRef ref;
  ref.path = sarpd::shippedDataDir() / "meshes" / "box_10x20x30_mm_ascii.stl";
  ref.scale = 0.001;
  ref.T_link_mesh.linear() =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ref.T_link_mesh.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  g.parts[1].mesh = ref;  // the clevis
  const std::vector<ToolPartMesh> parts = buildToolMeshes(g);
  ASSERT_EQ(parts.size(), 4U);
  EXPECT_EQ(parts[1].name, "clevis");
  EXPECT_EQ(parts[1].link, PsmLink::kWristPitch);
  const Mesh& m = parts[1].mesh_link;
  EXPECT_EQ(m.triangleCount(), 12U);
  expectGoodSolid(m);
  // The box [0, 10] x [0, 20] x [0, 30] mm turned 90 degrees about z: (x, y, z) -> (-y, x, z).
  expectBounds(m, Eigen::Vector3d(0.1 - 0.02, 0.2, 0.3), Eigen::Vector3d(0.1, 0.2 + 0.01, 0.33),
               1e-6);
  EXPECT_NEAR(signedVolume(m), 6e-6, 1e-10);
  // Parts without a MeshRef are still the parametric shapes.
  const ToolMeshOptions defaults;
  EXPECT_EQ(
      parts[0].mesh_link.triangleCount(),
      shaftMesh(ShaftShape{}, 24, defaults.max_edge_m, defaults.shaft_ring_growth).triangleCount());

  g.parts[1].mesh->path = ref.path.parent_path() / "missing.stl";
  const std::string message = errorOf([&] { (void)buildToolMeshes(g); });
  EXPECT_NE(message.find("missing.stl"), std::string::npos) << message;
}

TEST(ToolMesh, ShaftRingsAreDenseAtTheWristAndReachBothEnds) {
  const ShaftShape shaft{.radius = 0.004, .length = 0.35, .distal_z = 0.01};
  const std::vector<double> z = shaftRings(shaft, 0.0025, 1.25);
  ASSERT_GE(z.size(), 3U);
  EXPECT_DOUBLE_EQ(z.front(), 0.01 - 0.35);
  EXPECT_DOUBLE_EQ(z.back(), 0.01);
  EXPECT_NEAR(z.back() - z[z.size() - 2], 0.0025, 1e-12);
  for (std::size_t i = 1; i < z.size(); ++i)
    EXPECT_GT(z[i], z[i - 1]);
  // Spacings grow by 1.25 from the distal end (the last, proximal one takes what is left).
  for (std::size_t i = z.size() - 2; i >= 3; --i)
    EXPECT_NEAR((z[i - 1] - z[i - 2]) / (z[i] - z[i - 1]), 1.25, 1e-9) << i;
  // Few rings for 35 cm: the point is to be fine only where the camera looks.
  EXPECT_LT(z.size(), 25U);
  // Growth 1 gives even rings.
  const std::vector<double> even = shaftRings(shaft, 0.05, 1.0);
  EXPECT_EQ(even.size(), 8U);  // 0.35 / 0.05 = 7 bands
  const Mesh m = shaftMesh(shaft, 24, 0.0025, 1.25);
  expectGoodSolid(m);
  EXPECT_EQ(m.triangleCount(), (z.size() - 1) * 48U + 2U * 22U);
}

TEST(ToolMesh, ClevisAndJawsGetRingsAtTheEdgeLength) {
  const kinematics::ToolGeometry g = kinematics::builtinTool("LND400006").geometry;
  ToolMeshOptions options;
  options.max_edge_m = 0.001;
  const std::vector<ToolPartMesh> parts = buildToolMeshes(g, options);
  const std::vector<ToolPartMesh> coarser = buildToolMeshes(g);  // 2.5 mm
  ASSERT_EQ(parts.size(), coarser.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const ToolPartMesh& part = parts[i];
    if (part.name == "shaft") continue;
    SCOPED_TRACE(part.name);
    expectGoodSolid(part.mesh_link);
    // Every edge along the part's long axis (x for the clevis, z for the jaws) is at most
    // max_edge_m long; across it the shape's own facets remain.
    const int axis = part.name == "clevis" ? 0 : 2;
    for (std::size_t t = 0; t < part.mesh_link.indices.size(); t += 3) {
      for (int k = 0; k < 3; ++k) {
        const auto& a = part.mesh_link.positions[part.mesh_link.indices[t + k]];
        const auto& b = part.mesh_link.positions[part.mesh_link.indices[t + (k + 1) % 3]];
        ASSERT_LE(std::abs(a[axis] - b[axis]), 0.001F * 1.0001F);
      }
    }
    EXPECT_GT(part.mesh_link.triangleCount(), coarser[i].mesh_link.triangleCount());
  }
  options.max_edge_m = 0.0;
  EXPECT_NE(errorOf([&] { (void)buildToolMeshes(g, options); }).find("max_edge_m"),
            std::string::npos);
  options.max_edge_m = 0.0025;
  options.shaft_ring_growth = 0.5;
  EXPECT_NE(errorOf([&] { (void)buildToolMeshes(g, options); }).find("shaft_ring_growth"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::render

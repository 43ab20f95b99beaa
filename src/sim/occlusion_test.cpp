// The flap of tissue that hides a tool (occlusion.hpp): parsing, validation, and that the flap
// really lies between the camera and the wrist and covers the tool's wrist in the image.

#include <optional>
#include <random>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/sim/occlusion.hpp>

namespace sarpd::sim {
namespace {

TEST(Occlusion, ParsesArmStartAndDuration) {
  const OcclusionWindow w = parseOcclusion("PSM1:4.5:2");
  EXPECT_EQ(w.arm, "PSM1");
  EXPECT_DOUBLE_EQ(w.start_s, 4.5);
  EXPECT_DOUBLE_EQ(w.duration_s, 2.0);
  EXPECT_FALSE(w.activeAt(4.49));
  EXPECT_TRUE(w.activeAt(4.5));
  EXPECT_TRUE(w.activeAt(6.49));
  EXPECT_FALSE(w.activeAt(6.5));
  EXPECT_EQ(occludedArmIndex(w, {"PSM2", "PSM1"}), 1U);
}

TEST(Occlusion, BadTextIsAClearError) {
  for (const char* bad : {"PSM1:4", "PSM1:4:2:1", ":4:2", "PSM1:x:2", "PSM1:4:", "PSM1:-1:2",
                          "PSM1:4:0", "PSM1:4:nan"}) {
    SCOPED_TRACE(bad);
    try {
      (void)parseOcclusion(bad);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  try {
    (void)occludedArmIndex(parseOcclusion("PSM3:1:1"), {"PSM2", "PSM1"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("PSM2, PSM1"), std::string::npos) << e.what();
  }
  OccluderShape shape;
  shape.width_m = 0.0;
  EXPECT_THROW((void)occluderMesh(shape), Error);
}

// For random tool poses in front of the camera: the flap faces the camera, lies nearer than the
// wrist along the ray through it, and the wrist's and jaws' points project inside the flap's
// projected rectangle.
TEST(Occlusion, TheFlapHidesTheWrist) {
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  const OccluderShape shape;
  const render::Mesh mesh = occluderMesh(shape);
  ASSERT_EQ(mesh.positions.size(), 4U);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<double> q{0.4 * u(rng), 0.4 * u(rng), 0.12 + 0.03 * u(rng),
                                1.5 * u(rng), 1.0 * u(rng), 1.0 * u(rng)};
    const kinematics::PsmFk fk = psm.fk(q, 0.5);
    const geometry::Pose T_cam_base = kinematics::cameraFromBasePlacingWrist(
        fk, geometry::Vec3(0.03 * u(rng), 0.03 * u(rng), 0.12 + 0.02 * u(rng)),
        geometry::Vec3(0.5 * u(rng), 0.5 * u(rng), 0.75));
    const geometry::Pose T_cam_occ = occluderPoseHiding(fk, T_cam_base, shape);
    ASSERT_NEAR(
        (T_cam_occ.linear().transpose() * T_cam_occ.linear() - Eigen::Matrix3d::Identity()).norm(),
        0.0, 1e-9);
    // Facing the camera.
    EXPECT_LT(T_cam_occ.linear().col(2).dot(T_cam_occ.translation()), 0.0);
    // Where a ray from the camera through p meets the flap's plane, in the flap's frame.
    const auto onFlap = [&](const geometry::Vec3& p_cam) -> std::optional<geometry::Vec2> {
      const geometry::Vec3 n = T_cam_occ.linear().col(2);
      const double s = n.dot(T_cam_occ.translation()) / n.dot(p_cam);
      if (!(s > 0.0 && s < 1.0)) return std::nullopt;  // the flap must lie in front of p
      const geometry::Vec3 hit = T_cam_occ.inverse() * (s * p_cam);
      return hit.head<2>();
    };
    for (const auto link : {kinematics::PsmLink::kWristPitch, kinematics::PsmLink::kWristYaw,
                            kinematics::PsmLink::kTip, kinematics::PsmLink::kRoll}) {
      const geometry::Vec3 p = T_cam_base * fk.link(link).translation();
      const std::optional<geometry::Vec2> hit = onFlap(p);
      ASSERT_TRUE(hit.has_value()) << "trial " << trial;
      EXPECT_LT(std::abs(hit->x()), 0.5 * shape.length_m) << "trial " << trial;
      EXPECT_LT(std::abs(hit->y()), 0.5 * shape.width_m) << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400);
}

}  // namespace
}  // namespace sarpd::sim

#include <gtest/gtest.h>

#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/tool_placement.hpp>

namespace sarpd::kinematics {
namespace {

TEST(ToolPlacement, PutsTheWristWhereAskedWithTheShaftAlongTheDirection) {
  const Psm psm(builtinArm("PSM-Classic"), builtinTool("LND400006"));
  const PsmFk fk = psm.fk(std::array<double, 6>{0.2, -0.1, 0.15, 0.4, 0.3, -0.2}, 0.3);
  const Vec3 p_cam(0.01, -0.02, 0.11);
  const Vec3 shaft_dir = Vec3(1.0, -0.5, -0.8).normalized();
  const Pose T_cam_base = cameraFromBasePlacingWrist(fk, p_cam, shaft_dir);
  const Pose T_cam_roll = T_cam_base * fk.link(PsmLink::kRoll);
  EXPECT_LT((T_cam_roll.translation() - p_cam).norm(), 1e-12);
  // z of the roll frame points from the RCM towards the tip: against the shaft direction.
  EXPECT_LT((T_cam_roll.linear().col(2) + shaft_dir).norm(), 1e-12);
  // The RCM (the base origin) lies back along the shaft.
  const Vec3 rcm_cam = T_cam_base.translation();
  EXPECT_LT((rcm_cam - p_cam).normalized().dot(shaft_dir) - 1.0, 1e-12);
  EXPECT_GT((rcm_cam - p_cam).dot(shaft_dir), 0.0);
}

}  // namespace
}  // namespace sarpd::kinematics

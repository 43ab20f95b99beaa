#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {
namespace {

Pose tipInCamera(const ToolSceneState& tool) {
  return tool.T_cam_base * tool.fk.T_base_tip();
}

void expectPoseNear(const Pose& a, const Pose& b, double tolerance) {
  EXPECT_LE((a.translation() - b.translation()).norm(), tolerance);
  EXPECT_LE((a.linear() - b.linear()).norm(), tolerance);
}

TEST(RingsCarriedTo, AHeldRingKeepsItsPoseInItsHoldersTipAndTheOthersStay) {
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  SceneState frame;
  ToolSceneState tool;
  tool.fk = psm.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.4, -0.3}, 0.2);
  tool.T_cam_base =
      geometry::se3Exp((geometry::Vec6() << 0.01, 0.0, 0.1, 0.2, 0.1, 0.0).finished());
  frame.tools = {tool, tool};
  frame.tools[1].fk = psm.fk(std::vector<double>{-0.2, 0.1, 0.14, 0.0, -0.3, 0.2}, 0.1);
  for (int r = 0; r < 4; ++r) {
    frame.T_cam_ring.push_back(
        geometry::se3Exp((geometry::Vec6() << 0.01 * r, 0.02, 0.12, 0.1 * r, 0.0, 0.3).finished()));
  }
  // Later in the exposure: arm 0's joints moved, arm 1's base seen from elsewhere.
  std::vector<ToolSceneState> later = frame.tools;
  later[0].fk = psm.fk(std::vector<double>{0.12, -0.08, 0.125, 0.35, 0.45, -0.25}, 0.2);
  later[1].T_cam_base =
      geometry::se3Exp((geometry::Vec6() << 0.002, -0.001, 0.0, 0.0, 0.02, 0.0).finished()) *
      frame.tools[1].T_cam_base;
  // Ring 0 held by arm 1, ring 1 by none, ring 2 by arm 0, ring 3 by an arm that does not exist.
  const std::vector<std::optional<std::size_t>> holders{1, std::nullopt, 0, 7};

  const std::vector<Pose> rings = ringsCarriedTo(frame, later, holders);
  ASSERT_EQ(rings.size(), 4U);
  for (const auto& [ring, arm] : {std::pair{0, 1}, std::pair{2, 0}}) {
    const auto r = static_cast<std::size_t>(ring);
    const auto a = static_cast<std::size_t>(arm);
    expectPoseNear(tipInCamera(later[a]).inverse() * rings[r],
                   tipInCamera(frame.tools[a]).inverse() * frame.T_cam_ring[r], 1e-12);
    EXPECT_GT((rings[r].translation() - frame.T_cam_ring[r].translation()).norm(), 1e-4) << ring;
  }
  expectPoseNear(rings[1], frame.T_cam_ring[1], 0.0);
  expectPoseNear(rings[3], frame.T_cam_ring[3], 0.0);
  // At the frame's own instant nothing moves.
  const std::vector<Pose> same = ringsCarriedTo(frame, frame.tools, holders);
  for (std::size_t r = 0; r < same.size(); ++r)
    expectPoseNear(same[r], frame.T_cam_ring[r], 1e-12);
}

}  // namespace
}  // namespace sarpd::sim

#include <algorithm>

#include <sarpd/render/scene_meshes.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {
namespace {

/// A frame at `origin` whose z is `up` and whose x is the camera's x made orthogonal to it.
Pose frameWithUp(const Vec3& origin, const Vec3& up) {
  const Vec3 z = up.normalized();
  Vec3 x = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
  if (x.norm() < 1e-6) x = Vec3::UnitY() - Vec3::UnitY().dot(z) * z;
  x.normalize();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

}  // namespace

SceneMeshes sceneMeshesForLayout(const PegTransferLayout& layout) {
  layout.validate();
  render::PegBoardOptions board;
  board.peg_radius = layout.peg_radius;
  board.peg_height = layout.peg_height;
  // The board must hold every peg: their extent in the board plane.
  double half_x = 0.0;
  double half_y = 0.0;
  const Pose T_board_cam = frameWithUp(layout.board_centre_cam, layout.up_cam).inverse();
  for (const Vec3& p : layout.pegs_cam) {
    const Vec3 p_board = T_board_cam * p;
    half_x = std::max(half_x, std::abs(p_board.x()));
    half_y = std::max(half_y, std::abs(p_board.y()));
  }
  // A margin of 20 mm around the pegs, so the tissue shows around the board as in a training
  // box seen through an endoscope.
  board.width = 2.0 * half_x + 0.04;
  board.depth = 2.0 * half_y + 0.04;
  board.pegs_x = 1;  // the pegs are drawn apart, from the layout; this only sizes the plate
  board.pegs_y = 1;
  SceneMeshes meshes;
  meshes.board = render::pegBoardMesh(board);
  meshes.peg = render::pegMesh(layout.peg_radius, layout.peg_height);
  // The ring's cross-section: a tube as wide as the rim, no thicker than the ring.
  const double minor = std::min(0.5 * (layout.ring_outer_radius - layout.ring_inner_radius),
                                0.5 * layout.ring_thickness);
  meshes.ring = render::ringMesh(layout.graspRadius(), minor);
  return meshes;
}

SceneState sceneStateForLayout(const PegTransferLayout& layout) {
  layout.validate();
  SceneState s;
  s.T_cam_board = frameWithUp(layout.board_centre_cam, layout.up_cam);
  for (const Vec3& top : layout.pegs_cam)
    s.T_cam_peg.push_back(frameWithUp(top - layout.peg_height * layout.up_cam, layout.up_cam));
  for (const Vec3& centre : layout.ring_start_cam)
    s.T_cam_ring.push_back(frameWithUp(centre, layout.up_cam));
  return s;
}

std::vector<Pose> ringsCarriedTo(const SceneState& frame, std::span<const ToolSceneState> tools,
                                 std::span<const std::optional<std::size_t>> holders) {
  std::vector<Pose> rings = frame.T_cam_ring;
  for (std::size_t r = 0; r < rings.size() && r < holders.size(); ++r) {
    const std::optional<std::size_t> a = holders[r];
    if (!a || *a >= tools.size() || *a >= frame.tools.size()) continue;
    const ToolSceneState& then = frame.tools[*a];
    const ToolSceneState& now = tools[*a];
    const Pose T_cam_tip_frame = then.T_cam_base * then.fk.T_base_tip();
    const Pose T_cam_tip = now.T_cam_base * now.fk.T_base_tip();
    rings[r] = T_cam_tip * (T_cam_tip_frame.inverse() * frame.T_cam_ring[r]);
  }
  return rings;
}

}  // namespace sarpd::sim

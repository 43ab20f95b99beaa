#pragma once

// What the simulated endoscope sees at one frame, as plain data: the TRUE link poses of each tool,
// the TRUE hand-eye, and the scene objects, all handed in by the simulated world. The renderer
// keeps no state between frames apart from its meshes.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/render/mesh.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>

namespace sarpd::sim {

/// One tool as the camera truly sees it.
struct ToolSceneState {
  kinematics::PsmFk fk;                ///< link poses in the tool's base frame (true joints)
  Pose T_cam_base = Pose::Identity();  ///< TRUE hand-eye, left camera <- base
  bool visible = true;                 ///< false: not drawn, empty mask (e.g. an arm not in use)
};

struct SceneState {
  /// Selects the noise of this frame: same seed and frame index, same images.
  std::uint64_t frame_index = 0;
  std::vector<ToolSceneState> tools;  ///< in the order the renderer's tool meshes were given
  /// Board frame (origin at the centre of the top face, z towards the camera) in the left camera
  /// frame. The tissue background lies under the board, in this frame too.
  Pose T_cam_board = Pose::Identity();
  std::vector<Pose> T_cam_peg;   ///< each peg's base centre, z along the peg (up)
  std::vector<Pose> T_cam_ring;  ///< each ring's centre, z along its axis
  /// Flaps of tissue in front of a tool (occlusion.hpp), each drawn with SceneMeshes::occluder.
  std::vector<Pose> T_cam_occluder;
  /// Folds of tissue over the board (tissue_fold.hpp), each drawn with SceneMeshes::fold.
  std::vector<Pose> T_cam_fold;
};

/// The meshes of the scene objects, each in its own frame (scene_meshes.hpp).
struct SceneMeshes {
  render::Mesh board;     ///< board frame; may be empty (no board drawn)
  render::Mesh peg;       ///< peg frame; may be empty
  render::Mesh ring;      ///< ring frame; may be empty
  render::Mesh occluder;  ///< occluder frame (occluderMesh); may be empty (none drawn)
  render::Mesh fold;      ///< fold frame (tissueFoldMesh); may be empty (none drawn)
};

/// Board, peg and ring meshes matching a peg-transfer layout (its peg and ring sizes).
[[nodiscard]] SceneMeshes sceneMeshesForLayout(const PegTransferLayout& layout);

/// The static part of the scene from a layout: the board under the pegs, the pegs, the rings at
/// their start; no tools, frame 0. The world moves the rings and adds the tools.
[[nodiscard]] SceneState sceneStateForLayout(const PegTransferLayout& layout);

/// The rings when the tools are at `tools` instead of at frame.tools (another instant of the
/// frame's exposure: motion blur). A ring that an arm holds (holders[r], the arm's index in
/// frame.tools) keeps its pose relative to that arm's tip; the others stay where the frame has
/// them.
[[nodiscard]] std::vector<Pose> ringsCarriedTo(const SceneState& frame,
                                               std::span<const ToolSceneState> tools,
                                               std::span<const std::optional<std::size_t>> holders);

}  // namespace sarpd::sim

#pragma once

// A fold of tissue lifted over part of the peg board (issue 31): a sheet arched across its width,
// its two long edges on the board and its crest height_m above it, so that a tool working under
// it is hidden in part, and the rest of the tool is seen above it. It is a scene object like the
// board: the endoscope draws it with the tissue's texture, in front of whatever lies under it,
// so the tools' true silhouettes lose what it covers and its depth is the renderer's.
//
// The default lies over the right-hand pegs of the default peg transfer (sim/peg_transfer_setup
// .hpp), where arm A picks the third ring up and arm B sets it down: the tools go under it a few
// times a run.

#include <sarpd/geometry/types.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::sim {

struct TissueFoldShape {
  /// The crest's middle on the board, in the board frame (board_frame: x along the camera's x,
  /// y towards the top of the image).
  double centre_x_m = 0.025;
  double centre_y_m = 0.0;
  double width_m = 0.04;   ///< edge to edge on the board, across the crest
  double length_m = 0.07;  ///< along the crest
  double height_m = 0.04;  ///< the crest above the board's top face
  double yaw_rad = 0.0;    ///< the crest's direction from the board's y, about its normal
  int segments = 24;       ///< across the arch

  /// Throws sarpd::Error::inOptions("TissueFoldShape", field, ...).
  void validate() const;
};

/// The sheet in its own frame: the crest along y at x = 0, z up from the board (0 at its
/// edges), normals towards +z side. Open: drawn from both sides.
[[nodiscard]] render::Mesh tissueFoldMesh(const TissueFoldShape& shape);

/// T_board_fold: the fold's frame on the board.
[[nodiscard]] geometry::Pose boardFromFold(const TissueFoldShape& shape);

}  // namespace sarpd::sim

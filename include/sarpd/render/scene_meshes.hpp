#pragma once

// Scene pieces for the simulator's peg-transfer task: the board, its pegs, the rings. Metres, z up;
// the board frame has its origin at the centre of the board's top face (where the pegs stand).

#include <vector>

#include <Eigen/Core>

#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

struct PegBoardOptions {
  double width = 0.12;  ///< along x
  double depth = 0.08;  ///< along y
  double thickness = 0.006;
  int pegs_x = 3;
  int pegs_y = 2;
  double peg_radius = 0.0015;
  double peg_height = 0.025;
  double peg_spacing = 0.03;  ///< between neighbouring peg axes, along x and y
  /// sarpd::Error naming the field: sizes must be positive and the peg grid must fit on the board.
  void validate() const;
};

/// The board plate only: a box from z = -thickness to 0, centred in x and y.
[[nodiscard]] Mesh pegBoardMesh(const PegBoardOptions& options);
/// Base centre of each peg (z = 0) in the board frame: a pegs_x by pegs_y grid centred on the
/// origin, row by row (x fastest).
[[nodiscard]] std::vector<Eigen::Vector3d> pegPositions(const PegBoardOptions& options);
/// A capped cylinder about z from its base centre (z = 0) to z = height.
[[nodiscard]] Mesh pegMesh(double radius, double height, int segments = 24);
/// A torus about z centred on the origin: the tube of minor_radius around the circle of
/// major_radius in the xy plane.
[[nodiscard]] Mesh ringMesh(double major_radius, double minor_radius, int major_segments = 32,
                            int minor_segments = 12);

}  // namespace sarpd::render

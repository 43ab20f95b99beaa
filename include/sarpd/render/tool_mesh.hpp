#pragma once

// The drawable parts of a tool, each in its link's frame (kinematics/tool_geometry.hpp documents
// the part frames and shapes).

#include <string>
#include <vector>

#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

/// One drawable part of a tool: its mesh in the frame of `link`.
struct ToolPartMesh {
  std::string name;
  kinematics::PsmLink link = kinematics::PsmLink::kRoll;
  Mesh mesh_link;
};

struct ToolMeshOptions {
  int radial_segments = 24;  ///< around the shaft; the clevis's rounded edges get a quarter each
  /// sarpd::Error unless 8 <= radial_segments <= 1024.
  void validate() const;
};

/// The tool's parts from its ToolGeometry, in its order: each parametric shape (ShaftShape,
/// ClevisShape, JawShape) tessellated, or the MeshRef loaded with loadMesh and placed by
/// T_link_mesh and scale. Throws sarpd::Error for bad options, bad shape dimensions or a mesh file
/// that cannot be read.
[[nodiscard]] std::vector<ToolPartMesh> buildToolMeshes(const kinematics::ToolGeometry& geometry,
                                                        const ToolMeshOptions& options = {});

/// The parametric shapes alone (the frames of tool_geometry.hpp).
[[nodiscard]] Mesh shaftMesh(const kinematics::ShaftShape& shape, int radial_segments);
/// A block with its four edges along x rounded (radius: a quarter of the smaller width).
[[nodiscard]] Mesh clevisMesh(const kinematics::ClevisShape& shape, int radial_segments);
/// A wedge from z = 0 to length, width along x tapering from base_width to tip_width, thickness
/// along y on the jaw's side.
[[nodiscard]] Mesh jawMesh(const kinematics::JawShape& shape);

/// Corner radius clevisMesh() rounds with (for tests and documentation).
[[nodiscard]] double clevisEdgeRadius(const kinematics::ClevisShape& shape);

}  // namespace sarpd::render

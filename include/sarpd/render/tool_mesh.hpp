#pragma once

// The drawable parts of a tool, each in its link's frame (kinematics/tool_geometry.hpp documents
// the part frames and shapes).

#include <optional>
#include <string>
#include <vector>

#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

/// A part that is exactly a capped cylinder about its link's z axis (the parametric shaft).
struct CylinderPart {
  double radius = 0.0;
  std::vector<double> z_rings;  ///< increasing; the first and last are the caps
};

/// One drawable part of a tool: its mesh in the frame of `link`.
struct ToolPartMesh {
  std::string name;
  kinematics::PsmLink link = kinematics::PsmLink::kRoll;
  Mesh mesh_link;
  /// Set when mesh_link is a cylinder: the renderer's vertex warp then draws it from a
  /// cross-section made for each eye (render_options.hpp), which keeps its silhouette exact.
  std::optional<CylinderPart> cylinder;
};

/// How finely the parametric shapes are tessellated. The renderer's vertex warp
/// (render_options.hpp) distorts vertices exactly and draws straight edges between them, so an
/// edge spanning many pixels would miss the barrel distortion's curve: the clevis and jaws are
/// refined to max_edge_m (refineMesh), and the shaft gets rings, max_edge_m apart at its distal
/// end and each next one shaft_ring_growth times farther (the wrist end is where the camera looks;
/// the proximal end is usually far away or out of view, so a few rings are enough there).
struct ToolMeshOptions {
  int radial_segments = 24;  ///< around the shaft; the clevis's rounded edges get a quarter each
  double max_edge_m = 0.004;
  double shaft_ring_growth = 1.4;
  /// sarpd::Error naming the field unless 8 <= radial_segments <= 1024, 0.0001 <= max_edge_m
  /// <= 1 and 1 <= shaft_ring_growth <= 4.
  void validate() const;
};

/// The tool's parts from its ToolGeometry, in its order: each parametric shape (ShaftShape,
/// ClevisShape, JawShape) tessellated, or the MeshRef loaded with loadMesh and placed by
/// T_link_mesh and scale. Throws sarpd::Error for bad options, bad shape dimensions or a mesh file
/// that cannot be read.
[[nodiscard]] std::vector<ToolPartMesh> buildToolMeshes(const kinematics::ToolGeometry& geometry,
                                                        const ToolMeshOptions& options = {});

/// The parametric shapes alone (the frames of tool_geometry.hpp), without rings.
[[nodiscard]] Mesh shaftMesh(const kinematics::ShaftShape& shape, int radial_segments);
/// The shaft with rings from its distal end: the first first_ring_m away, each next spacing
/// ring_growth times the last (ToolMeshOptions explains why).
[[nodiscard]] Mesh shaftMesh(const kinematics::ShaftShape& shape, int radial_segments,
                             double first_ring_m, double ring_growth);
/// The z of those rings, increasing from the proximal end (distal_z - length) to distal_z.
[[nodiscard]] std::vector<double> shaftRings(const kinematics::ShaftShape& shape,
                                             double first_ring_m, double ring_growth);
/// A block with its four edges along x rounded (radius: a quarter of the smaller width).
/// ring_spacing_m > 0 cuts it along x at most that far apart.
[[nodiscard]] Mesh clevisMesh(const kinematics::ClevisShape& shape, int radial_segments,
                              double ring_spacing_m = 0.0);
/// A wedge from z = 0 to length, width along x tapering from base_width to tip_width, thickness
/// along y on the jaw's side.
/// ring_spacing_m > 0 cuts its sides along z at most that far apart.
[[nodiscard]] Mesh jawMesh(const kinematics::JawShape& shape, double ring_spacing_m = 0.0);

/// Corner radius clevisMesh() rounds with (for tests and documentation).
[[nodiscard]] double clevisEdgeRadius(const kinematics::ClevisShape& shape);

}  // namespace sarpd::render

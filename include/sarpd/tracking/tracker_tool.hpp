#pragma once

// What the tracker knows of one tool: its meshes (the template rasteriser's), the keypoints it
// cuts a template around, and the calibrated hand-eye of its arm (each PSM has its own base, so
// its own T_cam_base and its own filter).

#include <string>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::tracking {

struct TrackerTool {
  std::string name;                                 ///< e.g. "PSM1"
  std::vector<render::ToolPartMesh> parts;          ///< meshes in their link frames
  std::vector<kinematics::ToolKeypoint> keypoints;  ///< template anchors, on the links
  geometry::Pose T_cam_base_calib = geometry::Pose::Identity();
};

/// The anchors the tracker cuts templates around, for a tool drawn from `geometry`: where the
/// shaft ends at the wrist (its end edge and the clevis), the clevis between the pitch and yaw
/// axes, the yaw axis, and the tool's own keypoints (the jaw tips). None lies along the bare
/// shaft, whose template could slide along its axis (the aperture problem).
[[nodiscard]] std::vector<kinematics::ToolKeypoint> trackerKeypoints(
    const kinematics::ToolGeometry& geometry);

/// A tool with the tessellation of render::buildToolMeshes and trackerKeypoints(geometry).
/// Throws sarpd::Error for a geometry whose meshes cannot be built.
[[nodiscard]] TrackerTool makeTrackerTool(std::string name,
                                          const kinematics::ToolGeometry& geometry,
                                          const geometry::Pose& T_cam_base_calib);

}  // namespace sarpd::tracking

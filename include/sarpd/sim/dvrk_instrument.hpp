#pragma once

// The realistic world's instruments: dVRK's own needle-driver meshes (data/dvrk-model, from
// dvrk_model's URDF), each placed in sarpd's link frame at its URDF visual origin. The URDF's
// link frames are dVRK's modified-DH frames, as sarpd's are; the jaws hang on the tip's frame,
// which is the wrist-yaw frame turned by the tool's fixed tip rotation. The console never sees
// these: it keeps its parametric model, so what the camera shows differs from what the tracker
// and the display draw, by millimetres, as a real instrument does.

#include <filesystem>
#include <span>
#include <string_view>

#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>

namespace sarpd::sim {

/// One mesh of the URDF: which URDF link it hangs on and at which <visual><origin>, and the
/// sarpd link and part it becomes.
struct DvrkVisual {
  std::string_view part;       ///< sarpd's part name ("shaft" is drawn in the shaft's plastic)
  std::string_view mesh_file;  ///< under meshes/psm/
  std::string_view urdf_link;  ///< without dvrk_model's ${prefix}
  kinematics::PsmLink link;    ///< the sarpd link frame it is drawn in
  double xyz[3];               ///< the URDF's visual origin (m)
  double rpy[3];               ///< (rad), URDF order: R = Rz(yaw) Ry(pitch) Rx(roll)
};

/// The needle driver's visuals, as psm.base.urdf.xacro and psm.tool.sca.urdf.xacro give them.
[[nodiscard]] std::span<const DvrkVisual> dvrkNeedleDriverVisuals();

/// A URDF origin as a pose: translation xyz, rotation Rz(yaw) Ry(pitch) Rx(roll).
[[nodiscard]] geometry::Pose urdfOrigin(const double (&xyz)[3], const double (&rpy)[3]);

/// The world's geometry of `tool` drawn with dVRK's meshes from `dir` (data/dvrk-model): one
/// part per visual, each with its MeshRef (T_link_mesh = the visual origin, moved from the URDF's
/// jaw frames into sarpd's by the tool's tip rotation). Keypoints are `tool`'s (the world draws,
/// it does not track). Throws sarpd::Error naming a missing mesh file.
[[nodiscard]] kinematics::ToolGeometry dvrkInstrumentGeometry(
    const kinematics::ToolDefinition& tool, const std::filesystem::path& dir);

}  // namespace sarpd::sim

#include <array>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/dvrk_instrument.hpp>

namespace sarpd::sim {

namespace {

using kinematics::PsmLink;

// psm.base.urdf.xacro (tool_main_link, tool_wrist_link, tool_wrist_shaft_link) and
// psm.tool.sca.urdf.xacro (the rest), copied in data/dvrk-model/model/.
constexpr std::array<DvrkVisual, 7> kNeedleDriver{{
    {"shaft",
     "tool_main.dae",
     "tool_main_link",
     PsmLink::kInsertion,
     {0.0, 0.0, 0.041},
     {0.0, 0.0, 1.5708}},
    {"wrist_tube",
     "tool_wrist_link.dae",
     "tool_wrist_link",
     PsmLink::kRoll,
     {0.0, 0.0, -0.0091},
     {0.0, 0.0, 1.5708}},
    {"pitch_pin",
     "tool_wrist_shaft_link.dae",
     "tool_wrist_shaft_link",
     PsmLink::kRoll,
     {0.0, 0.00401, 0.0},
     {1.5708, 0.0, 0.0}},
    {"clevis",
     "tool_wrist_sca_link.dae",
     "tool_wrist_sca_link",
     PsmLink::kWristPitch,
     {0.0051, 0.0032, 0.0},
     {1.5708, 3.1416, 0.0}},
    {"yaw_pin",
     "tool_wrist_sca_shaft_link.dae",
     "tool_wrist_sca_shaft_link",
     PsmLink::kWristYaw,
     {0.0, -0.0002, -0.0025},
     {0.0, 0.0, 0.0}},
    {"jaw_1",
     "tool_wrist_sca_link_2.dae",
     "tool_wrist_sca_ee_link_1",
     PsmLink::kJaw1,
     {0.0, 0.0, 0.0},
     {0.0, 0.0, 0.0}},
    {"jaw_2",
     "tool_wrist_sca_link_2.dae",
     "tool_wrist_sca_ee_link_2",
     PsmLink::kJaw2,
     {0.0, 0.0, 0.0},
     {0.0, 3.1516, 0.0}},
}};

}  // namespace

std::span<const DvrkVisual> dvrkNeedleDriverVisuals() {
  return kNeedleDriver;
}

geometry::Pose urdfOrigin(const double (&xyz)[3], const double (&rpy)[3]) {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy[2], geometry::Vec3::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], geometry::Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy[0], geometry::Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = geometry::Vec3(xyz[0], xyz[1], xyz[2]);
  return T;
}

kinematics::ToolGeometry dvrkInstrumentGeometry(const kinematics::ToolDefinition& tool,
                                                const std::filesystem::path& dir) {
  kinematics::ToolGeometry g;
  g.keypoints = tool.geometry.keypoints;
  // The URDF's jaw links turn about the wrist-yaw axis from the wrist-yaw frame; sarpd's jaw
  // frames are the tip frame (wrist yaw * T_wristyaw_tip) turned by the same angle, so a jaw
  // link of the URDF is sarpd's jaw frame * inverse(the tip's rotation).
  geometry::Pose T_tip_wristyaw = geometry::Pose::Identity();
  T_tip_wristyaw.linear() = tool.T_wristyaw_tip.linear().transpose();
  for (const DvrkVisual& v : kNeedleDriver) {
    const std::filesystem::path path = dir / "meshes" / "psm" / std::string(v.mesh_file);
    if (!std::filesystem::is_regular_file(path))
      throw Error(fmt::format("dVRK instrument: mesh '{}' not found", path.string()));
    kinematics::MeshRef mesh;
    mesh.path = path;
    mesh.T_link_mesh = urdfOrigin(v.xyz, v.rpy);
    if (v.link == PsmLink::kJaw1 || v.link == PsmLink::kJaw2)
      mesh.T_link_mesh = T_tip_wristyaw * mesh.T_link_mesh;
    kinematics::ToolPart part;
    part.name = std::string(v.part);
    part.link = v.link;
    part.mesh = mesh;
    g.parts.push_back(std::move(part));
  }
  return g;
}

}  // namespace sarpd::sim

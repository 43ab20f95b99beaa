#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

kinematics::Psm ArmSetup::psm() const {
  return {kinematics::builtinArm(arm_model), kinematics::builtinTool(tool_model)};
}

std::vector<kinematics::Psm> WorldSetup::psms() const {
  std::vector<kinematics::Psm> out;
  for (const ArmSetup& arm : arms)
    out.push_back(arm.psm());
  return out;
}

std::vector<std::string> WorldSetup::armNames() const {
  std::vector<std::string> out;
  for (const ArmSetup& arm : arms)
    out.push_back(arm.name);
  return out;
}

std::vector<tracking::TrackerTool> trackerTools(const WorldSetup& world,
                                                const std::vector<kinematics::Psm>& psms) {
  std::vector<tracking::TrackerTool> out;
  for (std::size_t a = 0; a < world.arms.size() && a < psms.size(); ++a) {
    out.push_back(tracking::makeTrackerTool(world.arms[a].name, psms[a].tool().geometry,
                                            world.arms[a].T_cam_base_calibrated));
  }
  return out;
}

std::vector<std::vector<render::ToolPartMesh>> toolMeshes(
    const std::vector<kinematics::Psm>& psms) {
  std::vector<std::vector<render::ToolPartMesh>> out;
  for (const kinematics::Psm& psm : psms)
    out.push_back(render::buildToolMeshes(psm.tool().geometry));
  return out;
}

}  // namespace sarpd::sim

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

kinematics::Psm ArmSetup::psm() const {
  return {kinematics::builtinArm(arm_model), kinematics::builtinTool(tool_model)};
}

void setCalibratedHandEyes(WorldSetup& world, const std::vector<ArmHandEye>& handeyes) {
  for (const ArmHandEye& h : handeyes) {
    const auto arm = std::find_if(world.arms.begin(), world.arms.end(),
                                  [&](const ArmSetup& a) { return a.name == h.arm; });
    if (arm == world.arms.end())
      throw Error(
          fmt::format("a hand-eye is given for arm '{}', which this world does not have "
                      "(its arms: {})",
                      h.arm, fmt::join(world.armNames(), ", ")));
    arm->T_cam_base_calibrated = h.T_cam_base;
  }
}

kinematics::Psm ArmSetup::truePsm() const {
  return kinematic_errors ? trueKinematics(psm(), *kinematic_errors) : psm();
}

std::vector<kinematics::Psm> WorldSetup::psms() const {
  std::vector<kinematics::Psm> out;
  for (const ArmSetup& arm : arms)
    out.push_back(arm.psm());
  return out;
}

Instruments WorldSetup::instruments() const {
  return std::any_of(arms.begin(), arms.end(),
                     [](const ArmSetup& arm) { return arm.drawn_tool.has_value(); })
             ? Instruments::kDvrkMeshes
             : Instruments::kConsoleModel;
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

std::vector<std::vector<render::ToolPartMesh>> drawnToolMeshes(
    const WorldSetup& world, const std::vector<kinematics::Psm>& psms) {
  std::vector<std::vector<render::ToolPartMesh>> out;
  for (std::size_t a = 0; a < psms.size(); ++a) {
    const bool own = a < world.arms.size() && world.arms[a].drawn_tool;
    out.push_back(
        render::buildToolMeshes(own ? *world.arms[a].drawn_tool : psms[a].tool().geometry));
  }
  return out;
}

}  // namespace sarpd::sim

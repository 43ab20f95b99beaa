#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/dataset.hpp>

namespace sarpd::sim {

std::vector<console::ConsoleArm> consoleArms(const WorldSetup& world,
                                             std::span<const teleop::TeleopMappingOptions> mappings,
                                             std::span<const teleop::SlaveTarget> start_targets) {
  if (!mappings.empty() && mappings.size() != world.arms.size())
    throw Error(
        fmt::format("consoleArms: {} mappings for {} arms", mappings.size(), world.arms.size()));
  if (!start_targets.empty() && start_targets.size() != world.arms.size())
    throw Error(fmt::format("consoleArms: {} start targets for {} arms", start_targets.size(),
                            world.arms.size()));
  std::vector<console::ConsoleArm> out;
  for (std::size_t a = 0; a < world.arms.size(); ++a) {
    const ArmSetup& arm = world.arms[a];
    console::ConsoleArm c;
    c.name = arm.name;
    c.arm_model = arm.arm_model;
    c.tool_model = arm.tool_model;
    c.T_cam_base_calibrated = arm.T_cam_base_calibrated;
    if (!mappings.empty()) c.mapping = mappings[a];
    c.start = console::ArmStart{.q = arm.q0,
                                .jaw = arm.jaw0,
                                .T_base_tip = start_targets.empty() ? arm.psm().tipPose(arm.q0)
                                                                    : start_targets[a].T_base_tip};
    out.push_back(std::move(c));
  }
  return out;
}

WorldSetup recordedWorld(const console::ConsoleConfig& config) {
  WorldSetup world;
  world.scenario = kRecordedScenario;
  world.rig = config.rig;
  world.rig_calibrated = config.rig;
  for (const console::ConsoleArm& c : config.arms) {
    ArmSetup arm;
    arm.name = c.name;
    arm.arm_model = c.arm_model;
    arm.tool_model = c.tool_model;
    arm.T_cam_base_calibrated = c.T_cam_base_calibrated;
    arm.T_cam_base_true = c.T_cam_base_calibrated;
    world.arms.push_back(arm);
  }
  return world;
}

MasterSides::MasterSides(const std::vector<console::ConsoleArm>& arms,
                         const teleop::PredictorOptions& predictor) {
  // No link: the predicted tips are never compared with anything.
  for (const console::ConsoleArm& arm : arms)
    arms_.emplace_back(arm, predictor, 0);
}

}  // namespace sarpd::sim

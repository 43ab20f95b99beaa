#include <limits>
#include <memory>
#include <utility>

#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/frame_sequence.hpp>
#include <sarpd/sim/simulated_robot.hpp>
#include <sarpd/sim/zero_delay_drive.hpp>

namespace sarpd::sim {

FrameSequence simulateFrames(const ScenarioOptions& options, std::size_t count,
                             double frame_rate_hz, double control_rate_hz) {
  const Scenario scenario = makeScenario(options);  // validates
  FrameSequence out{scenario.world, {}};
  render::GlContext context(
      {.width = 2 * scenario.world.rig.left.width, .height = scenario.world.rig.left.height});
  SimulatedRobotOptions robot_options;
  robot_options.frame_rate_hz = frame_rate_hz;
  robot_options.seed = options.seed;
  SimulatedRobot robot(scenario.world, scenario.events, robot_options);
  const std::unique_ptr<CommandSource> commands = scenario.commands();
  if (count == 0) return out;
  ZeroDelayDrive drive;
  drive.arms = scenario.consoleArms();
  drive.control_period = teleop::secondsToNs(1.0 / control_rate_hz);
  drive.end = std::numeric_limits<TimeNs>::max();
  drive.on_frame = [&](RobotFrame&& frame) {
    out.frames.push_back(std::move(frame));
    return out.frames.size() < count;
  };
  driveWithoutDelay(robot, *commands, drive);
  return out;
}

}  // namespace sarpd::sim

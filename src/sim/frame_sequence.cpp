#include <memory>

#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/frame_sequence.hpp>
#include <sarpd/sim/simulated_robot.hpp>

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
  const TimeNs control_period = teleop::secondsToNs(1.0 / control_rate_hz);
  std::uint64_t master_index = 0;
  while (out.frames.size() < count) {
    const TimeNs next_master = static_cast<TimeNs>(master_index) * control_period;
    const std::optional<TimeNs> next_frame = robot.nextFrameTime();
    if (!next_frame) break;
    const TimeNs t = std::min(next_master, *next_frame);
    if (t == next_master) {
      robot.command(commands->at(t).targets, t);
      ++master_index;
    }
    robot.advance(t);
    if (t == *next_frame) out.frames.push_back(robot.capture(t));
  }
  return out;
}

}  // namespace sarpd::sim

#pragma once

// The robot side driven straight by the command source, with no link between them: what
// `sarpd sim record` stores (replay adds the delay) and what the tracker's tests and benchmarks
// feed on. The masters are mapped by the console's own master side (console::ArmTeleop, through
// MasterSides), as in the pipeline. The steps are the pipeline's robot-side ones in its order: a
// command at every control period, a camera frame whenever one is due, a command first when both
// fall at once.

#include <functional>
#include <vector>

#include <sarpd/console/console_config.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

struct ZeroDelayDrive {
  /// The arms as a console knows them (Scenario::consoleArms): their mappings and starts.
  std::vector<console::ConsoleArm> arms;
  TimeNs control_period = 10'000'000;  ///< between commands (> 0)
  TimeNs end = 0;                      ///< no step later than this
  /// Each command (the masters and the targets sent) before it reaches the robot (may be empty).
  std::function<void(const ConsoleCommand&)> on_command;
  /// Each camera frame; false stops the drive.
  std::function<bool(RobotFrame&&)> on_frame;
};

/// Steps robot and commands from time 0 until `drive.end`, until the robot has no more frames, or
/// until on_frame says stop. Throws sarpd::Error for a control period that is not positive.
void driveWithoutDelay(RobotSide& robot, CommandSource& commands, const ZeroDelayDrive& drive);

}  // namespace sarpd::sim

// The robot side driven straight by the command source (zero_delay_drive.hpp).

#include <algorithm>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/zero_delay_drive.hpp>

namespace sarpd::sim {

void driveWithoutDelay(RobotSide& robot, CommandSource& commands, const ZeroDelayDrive& drive) {
  if (drive.control_period <= 0)
    throw Error::inOptions("ZeroDelayDrive", "control_period", "must be positive");
  MasterSides console(drive.arms);
  std::uint64_t master_index = 0;
  while (true) {
    const TimeNs next_master = static_cast<TimeNs>(master_index) * drive.control_period;
    const std::optional<TimeNs> next_frame = robot.nextFrameTime();
    if (!next_frame) return;
    const TimeNs t = std::min(next_master, *next_frame);
    if (t > drive.end) return;
    if (t == next_master) {
      ConsoleCommand command = commands.at(t);
      sendThrough(console, command);
      if (drive.on_command) drive.on_command(command);
      robot.command(command.targets, t);
      ++master_index;
    }
    robot.advance(t);
    if (t == *next_frame && !drive.on_frame(robot.capture(t))) return;
  }
}

}  // namespace sarpd::sim

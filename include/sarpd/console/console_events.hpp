#pragma once

// What happened at the console that a log should say (the ROS node logs them; the simulator
// counts what it needs from the console's records instead).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <sarpd/teleop/clock.hpp>

namespace sarpd::console {

enum class ConsoleEventKind {
  kFrameRejected,    ///< a delayed frame failed a check (text: why)
  kInputRefused,     ///< a master sample or target was refused (text: why)
  kArmStarted,       ///< an arm follows its master, from its measured joints
  kArmNotReady,      ///< the robot does not take commands for an arm now (text: its state)
  kArmReady,         ///< it does again
  kTrackingChanged,  ///< an arm's tracker status changed (text: the new one)
  kTrackerFailed,    ///< the tracker threw (text: the error); the calibration is used
};
[[nodiscard]] std::string_view toString(ConsoleEventKind kind);

struct ConsoleEvent {
  teleop::TimeNs t = 0;  ///< the console's time
  ConsoleEventKind kind = ConsoleEventKind::kFrameRejected;
  std::optional<std::size_t> arm;
  std::string text;
};

}  // namespace sarpd::console

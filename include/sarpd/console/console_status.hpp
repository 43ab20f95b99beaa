#pragma once

// The console's statuses, as enums with the words the log and the HUD use: what became of a
// master's input, whether the robot takes commands for an arm, where the hand-eye an arm is drawn
// with came from, and why its overlay cannot be trusted at a moment.

#include <optional>
#include <string>
#include <string_view>

#include <sarpd/teleop/messages.hpp>
#include <sarpd/teleop/slave_response.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::console {

/// What the console did with one input of an arm (a master sample or a target).
enum class CommandStatus {
  kFollowing,         ///< a new target, sent
  kHolding,           ///< clutch pressed or no operator: the held target, sent again
  kRefused,           ///< the input was refused: the last good target sent again (or nothing)
  kWaitingForJoints,  ///< nothing sent: the arm follows only once its measured joints have come
  kArmNotReady,       ///< nothing sent: the robot does not take commands for the arm now
};
[[nodiscard]] std::string_view toString(CommandStatus status);

/// One input's outcome: the target to send (nothing when there is none) and why.
struct ArmCommand {
  std::optional<teleop::SlaveTarget> target;
  CommandStatus status = CommandStatus::kFollowing;
  /// The mapping's verdict on a master sample (eq. 1-2); nullopt for a target input.
  std::optional<teleop::MappingStatus> mapping;
};

/// dVRK's operating state of an arm (CRTK's operating_state: DISABLED, ENABLED, PAUSED, FAULT).
enum class OperatingState {
  kUnknown,  ///< not heard yet
  kDisabled,
  kEnabled,
  kPaused,
  kFault,
};
[[nodiscard]] std::string_view toString(OperatingState state);

/// What the robot says of an arm. Commands go only to an arm that is enabled and homed.
struct ArmState {
  OperatingState state = OperatingState::kEnabled;
  bool homed = true;
  [[nodiscard]] bool ready() const { return state == OperatingState::kEnabled && homed; }
};

/// Where the hand-eye an arm is drawn with came from.
enum class HandEyeSource {
  kCalibration,    ///< the calibration: the console does not track
  kTracker,        ///< the console's tracker
  kTrackerFailed,  ///< the calibration: the tracker threw (a bug) and is not called again
  kExternal,       ///< a hand-eye given to the console (a tracker on another machine)
};

/// Why an arm's overlay cannot be trusted now (HUD alerts); kNone: nothing known against it.
enum class Uncertainty {
  kNone,
  kVideoStale,     ///< the frame on screen is older than d/2 + stale_after_s
  kTrackerFailed,  ///< the tracker threw
  kNotTracking,    ///< the tracker is initialising or lost
  kOffPrediction,  ///< the frame's joints are off where the prediction put them
};
[[nodiscard]] std::string_view toString(Uncertainty uncertainty);

/// What an arm's overlay showed in a displayed frame.
enum class OverlayState {
  kShown,             ///< the predicted tool drawn
  kPredictionOff,     ///< the console shows the delayed images only
  kWaitingForJoints,  ///< the arm has not started (no measured joints yet)
};
[[nodiscard]] std::string_view toString(OverlayState state);

/// The dynamic predictor's fit as the HUD and a ROS node's status say it: "dynamic 41 ms, 6/6
/// joints", or what it waits for.
[[nodiscard]] std::string responseText(const teleop::SlaveResponseState& response);

}  // namespace sarpd::console

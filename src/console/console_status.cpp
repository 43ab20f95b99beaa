#include <fmt/format.h>

#include <sarpd/console/console_events.hpp>
#include <sarpd/console/console_status.hpp>

namespace sarpd::console {

std::string_view toString(CommandStatus status) {
  switch (status) {
    case CommandStatus::kFollowing:
      return "following";
    case CommandStatus::kHolding:
      return "holding";
    case CommandStatus::kRefused:
      return "refused";
    case CommandStatus::kWaitingForJoints:
      return "waiting for its joints";
    case CommandStatus::kArmNotReady:
      return "arm not ready";
  }
  return "unknown";
}

std::string_view toString(OperatingState state) {
  switch (state) {
    case OperatingState::kUnknown:
      return "UNKNOWN";
    case OperatingState::kDisabled:
      return "DISABLED";
    case OperatingState::kEnabled:
      return "ENABLED";
    case OperatingState::kPaused:
      return "PAUSED";
    case OperatingState::kFault:
      return "FAULT";
  }
  return "UNKNOWN";
}

std::string_view toString(Uncertainty uncertainty) {
  switch (uncertainty) {
    case Uncertainty::kNone:
      return "none";
    case Uncertainty::kVideoStale:
      return "video stale";
    case Uncertainty::kTrackerFailed:
      return "tracker failed";
    case Uncertainty::kNotTracking:
      return "not tracking";
    case Uncertainty::kOffPrediction:
      return "robot off prediction";
  }
  return "unknown";
}

std::string_view toString(OverlayState state) {
  switch (state) {
    case OverlayState::kShown:
      return "shown";
    case OverlayState::kPredictionOff:
      return "prediction off";
    case OverlayState::kWaitingForJoints:
      return "waiting for its joints";
  }
  return "unknown";
}

std::string_view toString(ConsoleEventKind kind) {
  switch (kind) {
    case ConsoleEventKind::kFrameRejected:
      return "frame rejected";
    case ConsoleEventKind::kInputRefused:
      return "input refused";
    case ConsoleEventKind::kArmStarted:
      return "arm started";
    case ConsoleEventKind::kArmNotReady:
      return "arm not ready";
    case ConsoleEventKind::kArmReady:
      return "arm ready";
    case ConsoleEventKind::kTrackingChanged:
      return "tracking changed";
    case ConsoleEventKind::kTrackerFailed:
      return "tracker failed";
  }
  return "unknown";
}

std::string responseText(const teleop::SlaveResponseState& r) {
  if (!r.sample_period_s) return "dynamic: learning the frame rate";
  if (r.joints_usable == 0 || !r.lag_ms)
    return fmt::format("dynamic: fitting ({} samples)", r.updates);
  return fmt::format("dynamic {:.0f} ms, {}/{} joints", *r.lag_ms, r.joints_usable, r.joints);
}

}  // namespace sarpd::console

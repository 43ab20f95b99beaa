#pragma once

// Watches one stream that should keep coming (the robot side's frames at the console): it is lost
// when nothing has come for `timeout`, and back at the first arrival after that. Each change is
// reported once, as an event, for the node to log and show; ROS-free, on the caller's clock.

#include <optional>

#include <sarpd/teleop/clock.hpp>

namespace sarpd::ros1 {

using teleop::TimeNs;

class LinkMonitor {
 public:
  enum class State { kWaiting, kUp, kLost };
  struct Event {
    State state = State::kUp;  ///< kUp: recovered (or first arrival), kLost: just lost
    TimeNs gap = 0;            ///< how long nothing came (kUp after kLost) or since the last one
  };

  explicit LinkMonitor(TimeNs timeout) : timeout_(timeout) {}

  /// Something arrived at `now`: an event when this is the first arrival or a recovery.
  std::optional<Event> arrived(TimeNs now);
  /// Called now and then: an event the first time the stream has been silent for the timeout.
  std::optional<Event> check(TimeNs now);

  [[nodiscard]] State state() const { return state_; }
  /// When the last arrival was (nothing before the first).
  [[nodiscard]] std::optional<TimeNs> lastArrival() const { return last_; }

 private:
  TimeNs timeout_;
  State state_ = State::kWaiting;
  std::optional<TimeNs> last_;
};

}  // namespace sarpd::ros1

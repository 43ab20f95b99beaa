#include <sarpd/ros/link_monitor.hpp>

namespace sarpd::ros1 {

std::optional<LinkMonitor::Event> LinkMonitor::arrived(TimeNs now) {
  const State before = state_;
  const TimeNs gap = last_ ? now - *last_ : 0;
  last_ = now;
  state_ = State::kUp;
  if (before == State::kUp) return std::nullopt;
  return Event{State::kUp, gap};
}

std::optional<LinkMonitor::Event> LinkMonitor::check(TimeNs now) {
  if (state_ != State::kUp || !last_ || now - *last_ < timeout_) return std::nullopt;
  state_ = State::kLost;
  return Event{State::kLost, now - *last_};
}

}  // namespace sarpd::ros1

#pragma once

// The link of the live viewer: a first-in first-out line whose delay may change while messages
// are in it (the panel's delay slider). A message sent at s comes out once now >= s + delay,
// with the delay as it is at `now`; the order is always the send order, so a shorter delay
// releases a burst and a longer one a pause, as a real link whose latency changes would.
// (teleop::DelayChannel, with jitter and loss, fixes its delay at construction: right for the
// experiments, not for a knob.)

#include <deque>
#include <utility>
#include <vector>

#include <sarpd/teleop/clock.hpp>

namespace sarpd::viewer {

using teleop::TimeNs;

template <typename T>
class DelayLine {
 public:
  /// `sent` does not decrease from call to call.
  void push(T payload, TimeNs sent) { line_.emplace_back(sent, std::move(payload)); }

  /// What has come out by `now` under `delay`, in send order.
  [[nodiscard]] std::vector<T> pop(TimeNs now, TimeNs delay) {
    std::vector<T> out;
    while (!line_.empty() && line_.front().first + delay <= now) {
      out.push_back(std::move(line_.front().second));
      line_.pop_front();
    }
    return out;
  }

  [[nodiscard]] std::size_t size() const { return line_.size(); }
  void clear() { line_.clear(); }

 private:
  std::deque<std::pair<TimeNs, T>> line_;
};

}  // namespace sarpd::viewer

#pragma once

// When the console displays (issue 10: "during faults the display keeps its rate"), as a display
// refreshing at the frame rate would:
//   - a good new frame is displayed when it arrives, but never sooner than one frame period after
//     the last new frame was (a jittery link delivers frames in bunches; only the newest of a
//     bunch is worth showing). A repeat does not hold a new frame back: the frame after a gap is
//     shown when it comes, not half a period later, so the display never drifts off the camera;
//   - when none has come 1.5 frame periods after the last new one, the last frame is shown again
//     (with the newest prediction over it, the HUD saying it is stale), then once a period until
//     frames come back.
// The slack (1 us on the one side, half a period on the other) keeps a healthy link, whose frames
// come exactly a period apart give or take a nanosecond of rounding, from ever holding a frame
// back or showing one twice: runs without faults display exactly what they did before.

#include <optional>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

using teleop::TimeNs;

class DisplayPacer {
 public:
  explicit DisplayPacer(TimeNs frame_period) : period_(frame_period) {
    if (frame_period <= 0) throw Error("DisplayPacer: the frame period must be > 0");
  }

  /// When the next display is due: with a new frame waiting, a period after the last new frame
  /// was shown; without, 1.5 periods after it, then a period after each repeat. Nothing before
  /// the first display (the first frame is shown when it comes).
  [[nodiscard]] std::optional<TimeNs> due(bool new_frame_waiting) const {
    if (!started_) return std::nullopt;
    if (new_frame_waiting) return last_new_ + period_ - kSlackNs;
    return last_ + (last_was_new_ ? period_ + period_ / 2 : period_);
  }
  /// Whether to display at t. The caller has a frame to show (a new one, or the last one).
  [[nodiscard]] bool displayNow(TimeNs t, bool new_frame_waiting) const {
    const std::optional<TimeNs> d = due(new_frame_waiting);
    return d ? t >= *d : new_frame_waiting;
  }
  /// Records a display at t, of a new frame or of the last one again.
  void displayed(TimeNs t, bool new_frame) {
    started_ = true;
    last_ = t;
    last_was_new_ = new_frame;
    if (new_frame) last_new_ = t;
  }

 private:
  static constexpr TimeNs kSlackNs = 1000;
  TimeNs period_;
  // A flag, not std::optional: GCC 12's sanitizer builds see an optional<TimeNs> copied out of
  // here as maybe-uninitialized (docs/hardening.md).
  bool started_ = false;
  TimeNs last_ = 0;      ///< the last display
  TimeNs last_new_ = 0;  ///< the last display of a new frame
  bool last_was_new_ = true;
};

}  // namespace sarpd::sim

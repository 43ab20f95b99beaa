#pragma once

// The demo's video, frame by frame. Each frame has four parts:
//   top (two quarters): the console's stereo AR view, left and right eye side by side, with its
//                       HUD: what the surgeon sees at master time t;
//   bottom left:        the same moment without prediction: the delayed images only;
//   bottom right:       the true future view: both eyes of the camera frame taken when the
//                       commands sent at t have executed (t + d/2), the frame the prediction's
//                       IoU and tip error are scored against (RunScorer's rule).
// That view arrives at the console d after t, so each frame is held back until it does: at most
// d x the display rate frames (at 720x576 and d = 1 s, 31 frames, 116 MB). Frames whose future
// was never taken (the run's last d/2) are sent at finish() with a neutral fill that says so.

#include <cstddef>
#include <deque>

#include <opencv2/core.hpp>

#include <sarpd/sim/pipeline.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

class DemoVideo {
 public:
  /// `half_delay`: d/2; `end`: the run's last time (for the progress fraction); `sink` gets each
  /// finished frame in display order. An empty sink makes every call a no-op.
  DemoVideo(TimeNs half_delay, TimeNs end, FrameSink sink);

  /// A frame the console displayed at master time t: `ar_side_by_side` its display of both eyes
  /// (2W x H, CV_8UC3), `left` and `right` the delayed images it was drawn over (W x H, BGR or
  /// grey).
  void displayed(TimeNs t, const cv::Mat& ar_side_by_side, const cv::Mat& left,
                 const cv::Mat& right);

  /// A camera frame taken at robot time `stamp` (the truth channel, before any fault): it is the
  /// future view of every held frame displayed at or before stamp - d/2 (1 us of slack).
  void taken(TimeNs stamp, const cv::Mat& left, const cv::Mat& right);

  /// Sends the frames still held, their future view marked as never taken.
  void finish();

  [[nodiscard]] std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    TimeNs t = 0;
    cv::Mat frame;  ///< composed but for the bottom right
  };
  void send(Held& held);

  TimeNs half_delay_;
  TimeNs end_;
  FrameSink sink_;
  std::deque<Held> held_;
};

/// The frame of DemoVideo without its bottom right (black): the top and the bottom left. A
/// (2W x 3H/2) CV_8UC3 image.
[[nodiscard]] cv::Mat composeDemoFrame(const cv::Mat& ar_side_by_side, const cv::Mat& left,
                                       const cv::Mat& right);

/// Draws both eyes of the true future view (or, when `left` is empty, a neutral fill saying it was
/// never taken) into the bottom right quarter of a frame of composeDemoFrame.
void drawFutureView(cv::Mat& frame, const cv::Mat& left, const cv::Mat& right);

}  // namespace sarpd::sim

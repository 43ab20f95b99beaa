#include <chrono>
#include <exception>
#include <utility>

#include <sarpd/console/tracker_runner.hpp>

namespace sarpd::console {

TrackerRunner::TrackerRunner(tracking::HandEyeTracker tracker, Mode mode)
    : tracker_(std::move(tracker)), mode_(mode) {
  snapshot_.results = tracker_.results();
  if (mode_ == Mode::kAsynchronous) worker_ = std::thread([this] { run(); });
}

TrackerRunner::~TrackerRunner() {
  if (worker_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    worker_.join();
  }
}

void TrackerRunner::submit(TrackerFrame frame) {
  if (mode_ == Mode::kSynchronous) {
    trackNow(frame);
    return;
  }
  // The worker tracks pixels of its own. Shared, a cv::Mat's pixels would be freed by whichever
  // thread drops the last reference, through a count kept inside OpenCV: ThreadSanitizer cannot
  // see that count (libopencv_core is not instrumented) and reported the console freeing pixels
  // the worker had read. And a caller could draw into a frame the worker is still reading.
  frame.left = frame.left.clone();
  frame.right = frame.right.clone();
  {
    const std::lock_guard lock(mutex_);
    if (pending_) ++snapshot_.frames_dropped;
    pending_ = std::move(frame);
  }
  wake_.notify_one();
}

TrackerSnapshot TrackerRunner::latest() const {
  const std::lock_guard lock(mutex_);
  return snapshot_;
}

void TrackerRunner::drain() {
  if (mode_ == Mode::kSynchronous) return;
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !pending_ && !busy_; });
}

void TrackerRunner::trackNow(const TrackerFrame& frame) {
  // Only this thread (the caller in synchronous mode, the worker otherwise) touches tracker_.
  {
    const std::lock_guard lock(mutex_);
    if (!snapshot_.error.empty()) return;
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<tracking::ToolTrackResult> results;
  try {
    if (frame.T_cam_camref.matrix() != T_cam_camref_tracked_.matrix()) {
      tracker_.cameraMoved(frame.T_cam_camref * T_cam_camref_tracked_.inverse());
      T_cam_camref_tracked_ = frame.T_cam_camref;
    }
    results = tracker_.track(frame.stamp_ns, frame.left, frame.right, frame.tools);
  } catch (const std::exception& e) {
    // Per-frame problems are results, not exceptions: this is a bug. The display goes on with
    // the last hand-eye and says so.
    const std::lock_guard lock(mutex_);
    snapshot_.error = e.what();
    return;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::lock_guard lock(mutex_);
  snapshot_.results = std::move(results);
  snapshot_.stamp_ns = frame.stamp_ns;
  snapshot_.T_cam_camref = frame.T_cam_camref;
  ++snapshot_.frames_tracked;
  total_track_s_ += seconds;
  snapshot_.mean_track_s = total_track_s_ / static_cast<double>(snapshot_.frames_tracked);
}

void TrackerRunner::run() {
  for (;;) {
    TrackerFrame frame;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      frame = std::move(*pending_);
      pending_.reset();
      busy_ = true;
    }
    trackNow(frame);
    {
      const std::lock_guard lock(mutex_);
      busy_ = false;
    }
    idle_.notify_all();
  }
}

}  // namespace sarpd::console

#pragma once

// The console's tracker stage (docs/architecture.md): each delayed frame that arrives is handed to
// the tracker; the display draws with the latest hand-eye it has. In lock-step the frame is tracked
// at once on the calling thread (deterministic per seed); in real time a worker thread tracks the
// newest frame handed to it and drops the ones it had no time for, so tracking never holds the
// display back (a "latest value" slot each way).

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::console {

/// One frame for the tracker: the images and the FK of the joints that came with them.
struct TrackerFrame {
  std::int64_t stamp_ns = 0;
  cv::Mat left;
  cv::Mat right;
  std::vector<tracking::ToolObservation> tools;
  /// Where the camera that took the frame is, in the camera the hand-eyes were calibrated in
  /// (T_cam_camref: the ECM's joints give it; the identity for a fixed camera). The tracker is
  /// told how far it moved since the last frame it tracked (HandEyeTracker::cameraMoved).
  geometry::Pose T_cam_camref = geometry::Pose::Identity();
};

/// What the tracker last produced, and for which frame.
struct TrackerSnapshot {
  std::vector<tracking::ToolTrackResult> results;  ///< one per tool
  std::optional<std::int64_t> stamp_ns;            ///< the frame tracked; nullopt before any
  /// The camera of the frame tracked (TrackerFrame::T_cam_camref): the results' hand-eyes are in
  /// it.
  geometry::Pose T_cam_camref = geometry::Pose::Identity();
  std::uint64_t frames_tracked = 0;
  std::uint64_t frames_dropped = 0;  ///< handed over but replaced before the worker got to them
  double mean_track_s = 0.0;         ///< wall time per tracked frame
  std::string error;                 ///< set when the tracker threw (a bug): it is not called again
};

class TrackerRunner {
 public:
  enum class Mode { kSynchronous, kAsynchronous };

  TrackerRunner(tracking::HandEyeTracker tracker, Mode mode);
  ~TrackerRunner();
  TrackerRunner(const TrackerRunner&) = delete;
  TrackerRunner& operator=(const TrackerRunner&) = delete;

  /// Synchronous: tracks the frame now. Asynchronous: leaves a copy of the images for the worker
  /// (replacing a frame it has not started), so the caller may reuse or write to its own.
  void submit(TrackerFrame frame);
  /// The latest results (the calibration, initialising, before the first frame is tracked).
  [[nodiscard]] TrackerSnapshot latest() const;
  /// Asynchronous: waits until every submitted frame has been tracked or dropped.
  void drain();

 private:
  void run();
  void trackNow(const TrackerFrame& frame);  // with the lock not held

  tracking::HandEyeTracker tracker_;
  Mode mode_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::optional<TrackerFrame> pending_;
  bool busy_ = false;
  bool stop_ = false;
  TrackerSnapshot snapshot_;
  double total_track_s_ = 0.0;
  /// The camera of the last frame given to tracker_ (only the tracking thread touches it).
  geometry::Pose T_cam_camref_tracked_ = geometry::Pose::Identity();
  std::thread worker_;
};

}  // namespace sarpd::console

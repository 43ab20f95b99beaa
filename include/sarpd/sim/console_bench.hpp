#pragma once

// The console's live speed (`sarpd bench console`, docs/datasets.md): a recorded dataset's frames
// replayed on the wall clock at their recorded rate, as a robot side would send them, to a
// console::Console that tracks (on its worker), predicts (the dataset's commands at the control
// rate), draws both eyes and presents them side by side in a window's framebuffer (what
// sarpd_console's windows show); with `readback`, it also reads both back (what sarpd_console
// publishes on its image_ar topics). One thread
// stands for the link: at each frame's time it puts the frame, loaded beforehand, in a slot,
// replacing one the console has not taken (skipped). The console takes the newest, receives and
// displays it. The same replay with a console that draws the images only (no prediction, no
// tracking) is the pass-through it is compared with, in the same run.

#include <cstddef>
#include <optional>
#include <string>

#include <sarpd/sim/dataset.hpp>
#include <sarpd/tracking/track_status.hpp>

namespace sarpd::sim {

struct ConsoleBenchOptions {
  /// Seconds of the dataset to replay; 0: all of it.
  double duration_s = 0.0;
  /// Arrivals in the first warmup_s are displayed but not timed (the tracker's first search,
  /// the driver's first frames).
  double warmup_s = 1.0;
  bool tracking = true;
  tracking::TrackingEyes eyes = tracking::TrackingEyes::kStereo;
  /// Frames a second given to the tracker, as sarpd_console's ~tracking_rate_hz (0: every one).
  double tracking_rate_hz = 10.0;
  /// Each display also read back, both eyes (the ROS topics' cost), not only presented.
  bool readback = false;
  /// Also replays the console with its tissue depth on (ConsoleOptions::tissue, issue 31), to
  /// compare with the run without it.
  bool tissue_depth = false;
  /// Also replays the console with a moving endoscope's predicted view (issue 31), the tissue
  /// depth on as well: the frames' ECM at its home, the camera commanded 5 deg of yaw, 3 of pitch
  /// and 5 mm of insertion away, so that every display is warped (the worst case).
  bool view_warp = false;
  /// Throws sarpd::Error::inOptions("ConsoleBenchOptions", field, ...).
  void validate() const;
};

/// One replay's figures (wall clock).
struct ConsoleReplayTiming {
  std::size_t frames = 0;       ///< that arrived after the warm-up
  std::size_t displayed = 0;    ///< of those, displayed
  std::size_t skipped = 0;      ///< of those, replaced before the console took them
  double display_fps = 0.0;     ///< displayed / the timed stretch's length
  double latency_ms_p50 = 0.0;  ///< a frame's arrival to its display and readback
  double latency_ms_p95 = 0.0;
  double track_hz = 0.0;  ///< frames tracked a second (0 without tracking)
  /// The tissue depth's own cost per display (DisplayRecord::tissue_time_s); 0 when off.
  double tissue_ms_p50 = 0.0;
  double tissue_ms_p95 = 0.0;
  /// The predicted view's depth and warp per display (DisplayRecord::camera.warp_time_s); 0 when
  /// off.
  double warp_ms_p50 = 0.0;
  double warp_ms_p95 = 0.0;
};

struct ConsoleBenchResult {
  ConsoleReplayTiming console;
  ConsoleReplayTiming passthrough;
  std::optional<ConsoleReplayTiming> with_tissue;  ///< ConsoleBenchOptions::tissue_depth
  std::optional<ConsoleReplayTiming> with_warp;    ///< ConsoleBenchOptions::view_warp
  int width = 0;                                   ///< per eye
  int height = 0;
  double frame_rate_hz = 0.0;  ///< the dataset's
  double duration_s = 0.0;     ///< replayed
};

/// Replays `dataset` twice (pass-through, then the console). Makes its own GL contexts (none may
/// be current on the calling thread). sarpd::Error for bad options or a dataset too short to time.
[[nodiscard]] ConsoleBenchResult benchConsole(const Dataset& dataset,
                                              const ConsoleBenchOptions& options);

}  // namespace sarpd::sim

#pragma once
// The whole predictive-display loop in lock-step on a simulated clock (DESIGN §6-7, issue 5):
//
//   scripted operator (100 Hz) -> TeleopMapping per arm -> DelayChannel d/2 -> SimulatedPsm
//   -> at each video frame the EndoscopeRenderer draws the TRUE scene (slave FK, true hand-eye)
//   -> DelayChannel d/2 back (the images and the joints measured with them, stamped together)
//   -> console: Predictor per arm on the mapping's target, StereoArRenderer draws the predicted
//      tools (calibrated hand-eye) over the delayed images with the opacity of eq. 7-8 and a HUD.
//
// Time is integer nanoseconds and moves from event to event (master sample, delivery, frame), so a
// run is deterministic for a seed; only the measured render frame rate depends on the machine.
// Tracking does not exist yet: the console always uses the calibrated hand-eye.
//
// THREADING: run() creates its own headless GL context on the calling thread.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/sim/metrics.hpp>

namespace sarpd::sim {

struct LockstepPipelineOptions {
  double delay_s = 1.0;            ///< round trip d; each direction delays d/2 (eq. 3)
  double duration_s = 30.0;        ///< simulated seconds of console time
  std::uint64_t seed = 1;          ///< operator variation, hand-eye error directions, camera noise
  double frame_rate_hz = 30.0;     ///< endoscope and display frame rate
  double control_rate_hz = 100.0;  ///< the operator's master sample rate
  /// The calibrated hand-eye given to the console differs from the true one by this much
  /// (translation, rotation; the direction is drawn from `seed`, one per arm). 0/0: exact.
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  bool prediction = true;  ///< false: the display shows the delayed images only
  /// Frames in the first warmup_s of display time are kept but left out of the summary.
  double warmup_s = 1.0;
  /// OpenCV stereo calibration of the endoscope (T in mm), e.g. data/davinci-tooltrack/.
  std::filesystem::path calibration;
  /// Throws sarpd::Error::inOptions("LockstepPipelineOptions", field, ...).
  void validate() const;
};

struct LockstepResult {
  std::vector<FrameMetrics> frames;  ///< one per displayed frame, in display order
  MetricsSummary summary;
  RunInfo run;
  double wall_s = 0.0;  ///< wall-clock duration of the run
};

/// Called for each displayed frame with the composed video image (CV_8UC3: the stereo AR view
/// side by side on top, the same moment without prediction at half size below) and the fraction
/// of the run done.
using LockstepFrameSink = std::function<void(const cv::Mat& video_frame, double progress)>;

class LockstepPipeline {
 public:
  /// Validates the options (sarpd::Error).
  explicit LockstepPipeline(LockstepPipelineOptions options);
  /// Runs the simulation from t = 0 to duration_s. Throws sarpd::Error for set-up problems (no GL
  /// context, unreadable calibration); per-frame problems are statuses inside the metrics.
  LockstepResult run(const LockstepFrameSink& sink = {}) const;
  [[nodiscard]] const LockstepPipelineOptions& options() const { return options_; }

 private:
  LockstepPipelineOptions options_;
};

}  // namespace sarpd::sim

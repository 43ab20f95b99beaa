#pragma once

// The console's stage of the pipeline (DESIGN §1, §4): per master sample, the commands and the
// predictor of each arm (the slave's own servo step on the same targets); per delayed frame that
// arrives, the stereo AR display (the predicted tools through the CALIBRATED hand-eye over the
// delayed images, opacity of eq. 7-8, outline, HUD) and the video frame. It also scores the
// predictions (DESIGN §7): a prediction shown at console time t is compared with the frame the
// robot took at t + d/2, once that frame (with its ground truth) has come back.
//
// The lock-step and the real-time pipelines both drive this one class.
//
// THREADING: needs a current GL context on the calling thread (the display's and the silhouette
// renderer's), from construction to destruction.

#include <functional>
#include <map>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/tracker_runner.hpp>
#include <sarpd/sim/world_setup.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>

namespace sarpd::sim {

struct ConsoleSideOptions {
  double delay_s = 1.0;    ///< round trip d, for the HUD and to know when a prediction executes
  bool prediction = true;  ///< false: the display shows the delayed images only
  /// The tracker corrects each arm's hand-eye on the delayed frames (false: the calibration).
  bool tracking = true;
  tracking::TrackingEyes tracking_eyes = tracking::TrackingEyes::kStereo;
  /// The tracker's region-based search for tools its keypoints miss (HandEyeTrackerOptions).
  bool tracking_acquisition = true;
  /// The tracker's solve over the last seconds' keypoints (HandEyeTrackerOptions::window_solve).
  bool tracking_window_solve = true;
  /// On a worker thread with the newest frame (real time) or at once on the display's thread
  /// (lock-step: deterministic).
  bool asynchronous_tracking = false;
  /// The predicted tools' opacity (eq. 7-8).
  teleop::OpacityOptions opacity;
  /// Keep each displayed prediction until score() compares it with the truth (the metrics).
  /// false: nothing is kept, score() finds nothing (a live viewer that runs for hours).
  bool score_predictions = true;
  /// display() composes the video image (a readback of the AR view). false: Displayed::video
  /// stays empty; the AR view is still in renderer() (a window presents it from there).
  bool compose_video = true;

  void validate() const;
};

class ConsoleSide {
 public:
  ConsoleSide(const WorldSetup& world, std::unique_ptr<CommandSource> commands,
              ConsoleSideOptions options);
  ~ConsoleSide();
  ConsoleSide(const ConsoleSide&) = delete;
  ConsoleSide& operator=(const ConsoleSide&) = delete;
  /// Waits for the tracker's worker to finish what it was given (asynchronous tracking).
  void finishTracking();

  /// The master sample of time t through the command source; each arm's predictor steps on its
  /// target. Returns the command (its targets go to the robot).
  ConsoleCommand sample(TimeNs t);

  /// Scores the predictions whose commands the robot had executed when it took `frame` (shown
  /// at or before frame.stamp - d/2) against the frame's ground truth. A frame without any (a
  /// real robot's: FrameTruth all empty) scores nothing and forgets those predictions; one with
  /// truth for another number of arms is a sarpd::Error.
  void score(const RobotFrame& frame);

  /// Displays a delayed frame at console time t: the metrics of the displayed frame (its
  /// prediction is scored later by score()) and the video image (CV_8UC3: the stereo AR view side
  /// by side on top, the same moment without prediction at half size below).
  struct Displayed {
    FrameMetrics& metrics;  ///< valid until the next display()
    cv::Mat video;
    /// Per arm, base frame: the tip by the joints that came with the frame (what the image
    /// shows, as the console knows it), which eq. 7-8's opacity compared the prediction with.
    std::vector<Pose> T_base_tip_shown;
  };
  Displayed display(const RobotFrame& frame, TimeNs t);

  [[nodiscard]] const std::vector<FrameMetrics>& frames() const { return frames_; }
  [[nodiscard]] std::vector<FrameMetrics> takeFrames() { return std::move(frames_); }
  [[nodiscard]] std::vector<std::string> toolNames() const;

  /// The compositor the displayed frames are drawn with (e.g. to present them in a window).
  [[nodiscard]] render::StereoArRenderer& renderer() { return display_; }
  /// Arm a's prediction after the last sample().
  [[nodiscard]] const teleop::Prediction& prediction(std::size_t a) const {
    return predictors_.at(a).current();
  }

  // Live changes (the viewer's panel); each takes effect from the next sample() or display().
  /// The round trip d: the HUD's figure and when a shown prediction executes (score()).
  void setDelay(double delay_s);
  void setPrediction(bool on) { options_.prediction = on; }
  /// Off: the overlay uses the calibrated hand-eye and the tracker gets no frames; on again, it
  /// resumes from its last state. No effect when the console was built without tracking.
  void setTracking(bool on) { tracking_on_ = on; }
  [[nodiscard]] bool tracking() const { return tracker_ && tracking_on_; }
  /// Throws sarpd::Error naming the OpacityOptions field.
  void setOpacity(const teleop::OpacityOptions& opacity);
  [[nodiscard]] const ConsoleSideOptions& options() const { return options_; }

 private:
  struct Pending {
    std::size_t frame = 0;  ///< index into frames_
    std::vector<kinematics::PsmFk> fk;
    std::vector<Pose> T_cam_base;  ///< the hand-eye each tool was drawn with
  };

  WorldSetup world_;
  std::unique_ptr<CommandSource> commands_;
  ConsoleSideOptions options_;
  TimeNs half_delay_ = 0;
  std::vector<kinematics::Psm> psms_;
  std::vector<teleop::Predictor> predictors_;
  render::StereoArRenderer display_;
  EndoscopeRenderer mask_camera_;
  std::vector<std::vector<kinematics::ToolKeypoint>> keypoints_;  ///< the tracker's, per arm
  std::unique_ptr<TrackerRunner> tracker_;                        ///< null when tracking is off
  bool tracking_on_ = true;                                       ///< setTracking()
  std::multimap<TimeNs, Pending> pending_;  ///< keyed by the execution time on the robot
  std::vector<FrameMetrics> frames_;
  std::optional<TimeNs> last_display_;
  double hud_fps_ = 0.0;
};

}  // namespace sarpd::sim

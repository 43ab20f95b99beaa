#pragma once

// The console's stage of the pipeline (DESIGN §1, §4): per master sample, the commands and the
// predictor of each arm (the slave's own servo step on the same targets); per delayed frame that
// arrives, the checks of frame_check.hpp; per display, the stereo AR view (the predicted tools
// through the CALIBRATED hand-eye over the newest good frame, opacity of eq. 7-8, outline, HUD)
// and the video frame. It also scores the predictions (DESIGN §7): a prediction shown at console
// time t is compared with the frame the robot took at t + d/2, once that frame (with its ground
// truth) has come back.
//
// Faults (issue 10): the drivers display at the frame rate whether or not a good frame arrived
// (display_pacer.hpp), so a frame may be shown again; the HUD then says the video is stale. A
// rejected frame or master command never reaches the overlay: the last good frame stays on
// screen, the last good command is sent again. Each arm's overlay is marked uncertain while the
// video is stale, its tracker is not tracking, or the newest frame's joints are off where the
// prediction said they would be (the robot is not following: the link towards it is down).
//
// The lock-step and the real-time pipelines both drive this one class.
//
// THREADING: needs a current GL context on the calling thread (the display's and the silhouette
// renderer's), from construction to destruction.

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/frame_check.hpp>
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
  /// The checks on arriving frames (frame_check.hpp).
  FrameCheckOptions frame_check{};
  /// The HUD marks the video stale, and every overlay uncertain, when the frame shown is older
  /// than d/2 + this: three frame periods at 30 Hz, above the jitter of a healthy link.
  double stale_after_s = 0.1;
  /// A new frame whose joints put an arm's tip further than this from where the prediction made
  /// for that moment put it marks the arm uncertain. The simulated robot follows the prediction
  /// to well under a millimetre; a link towards the robot that is down or late does not.
  double follow_tolerance_m = 0.005;
  /// An alert for a rejected frame or command stays on the HUD this long after the last one.
  double alert_hold_s = 1.0;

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
  /// target. Returns the command (its targets go to the robot). A target that is not finite is
  /// refused and replaced by the arm's last good one (stamped t): it never reaches the predictor
  /// or the robot.
  ConsoleCommand sample(TimeNs t);

  /// Scores the predictions whose commands the robot had executed when it took `frame` (shown
  /// at or before frame.stamp - d/2) against the frame's ground truth. A frame without any (a
  /// real robot's: FrameTruth all empty) scores nothing and forgets those predictions; one with
  /// truth for another number of arms is a sarpd::Error.
  void score(const RobotFrame& frame);

  /// A delayed frame arrives at console time t. A good one (checkFrame) is the frame the next
  /// display() shows; the reason it was refused otherwise (counted in rejections()).
  FrameRejection receive(const RobotFrame& frame, TimeNs t);
  [[nodiscard]] bool hasFrame() const { return shown_.has_value(); }
  /// A good frame has arrived that display() has not shown yet.
  [[nodiscard]] bool hasNewFrame() const { return shown_ && !shown_displayed_; }

  /// Displays the newest good frame at console time t, again if no new one has come: the
  /// metrics of the displayed frame (its prediction is scored later by score()) and the video
  /// image (CV_8UC3: the stereo AR view side by side on top, the same moment without prediction
  /// at half size below). Only a new frame goes to the tracker. sarpd::Error before any frame.
  struct Displayed {
    FrameMetrics& metrics;  ///< valid until the next display()
    cv::Mat video;
    /// Per arm, base frame: the tip by the joints that came with the frame (what the image
    /// shows, as the console knows it), which eq. 7-8's opacity compared the prediction with.
    std::vector<Pose> T_base_tip_shown;
  };
  Displayed display(TimeNs t);
  [[nodiscard]] const RejectedInputs& rejections() const { return rejections_; }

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

  // Faults (issue 10).
  std::optional<RobotFrame> shown_;  ///< the newest good frame
  bool shown_displayed_ = false;
  std::vector<double> off_prediction_m_;  ///< per arm: shown_'s tip against the prediction
  /// Per master sample: its time and each arm's predicted tip (base frame), the last few
  /// seconds, to compare an arriving frame with what was predicted for its moment.
  std::deque<std::pair<TimeNs, std::vector<Vec3>>> predicted_tips_;
  std::vector<teleop::SlaveTarget> last_good_targets_;
  RejectedInputs rejections_;
  std::optional<std::pair<TimeNs, FrameRejection>> last_frame_rejection_;
  std::optional<TimeNs> last_master_rejection_;
};

}  // namespace sarpd::sim

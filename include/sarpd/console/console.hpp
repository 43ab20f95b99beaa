#pragma once

// The console (docs/architecture.md): the one class a surgeon's side of sarpd is, whoever drives it
// (the lock-step and real-time pipelines, `sarpd view`, `sarpd replay`, every ROS node). In:
// timestamped master samples (pose, gripper, clutch, operator presence) or slave targets, the
// robot's state of each arm, and the delayed frames of joints and images. Out: the commands to
// send, the display (both eyes with the HUD, and a record of what each arm's overlay showed), and
// the events a log should say. Inside: the mapping and predictor per arm (ArmTeleop), the checks
// on arriving frames (frame_check.hpp), the tracker (TrackerRunner), the overlay rule
// (overlay_rule.hpp) and the renderer.
//
// What the console cannot vouch for it says: a frame older than d/2 + stale_after_s is stale; an
// arm's overlay is uncertain while the video is stale, its tracker is not tracking, or the newest
// frame's joints are off where the prediction said (the robot is not following). A rejected
// frame or input never reaches the overlay: the last good frame stays on screen, the last good
// command is sent again.
//
// THREADING: master(), target(), setArmState(), setHandEye() and resync() may be called from
// any thread (one mutex guards the arms); receive(), display() and the rest on the thread whose
// GL context was current at construction, until destruction.

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/console/arm_teleop.hpp>
#include <sarpd/console/camera_predictor.hpp>
#include <sarpd/console/console_config.hpp>
#include <sarpd/console/console_events.hpp>
#include <sarpd/console/delayed_frame.hpp>
#include <sarpd/console/display_record.hpp>
#include <sarpd/console/frame_check.hpp>
#include <sarpd/console/tissue_occlusion.hpp>
#include <sarpd/console/tracker_runner.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>

namespace sarpd::console {

class Console {
 public:
  /// Validates the config (sarpd::Error naming the field); needs a current GL context.
  explicit Console(ConsoleConfig config);
  ~Console();
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;

  [[nodiscard]] std::size_t arms() const { return config_.arms.size(); }
  [[nodiscard]] const std::string& armName(std::size_t arm) const;
  [[nodiscard]] const ConsoleConfig& config() const { return config_; }

  // The master side (any thread).
  /// A master sample of arm `arm`, stamped on the console's clock (the frames' time base).
  ArmCommand master(std::size_t arm, const teleop::MasterSample& sample);
  /// A slave target of arm `arm` from a source that is not a master (a recording's commands).
  ArmCommand target(std::size_t arm, const teleop::SlaveTarget& target);
  /// What the robot says of arm `arm` (dVRK's operating_state): no command goes to an arm that
  /// is not enabled and homed, and it starts again from its measured joints once it is. `t`: when
  /// the robot said so (the console's clock), for the event.
  void setArmState(std::size_t arm, const ArmState& state, TimeNs t);
  /// The robot side restarted: every arm starts again from its next measured joints.
  void resync();
  /// A camera command (the ECM's joints the camera control asks for, at console time t): the
  /// target to send, and the camera the predicted view will be drawn from once it arrives;
  /// nullopt when refused (not finite; counted with the master inputs' refusals). sarpd::Error
  /// for a console without an ECM (ConsoleConfig::ecm).
  std::optional<kinematics::EcmJoints> camera(const kinematics::EcmJoints& target, TimeNs t);
  /// A hand-eye for `arm` from elsewhere (a tracker on another machine), drawn with when the
  /// console does not track itself, `source` on the HUD.
  void setHandEye(std::size_t arm, const Pose& T_cam_base, const std::string& source);
  /// Arm `arm`'s prediction after the last input (a copy: another thread may be changing it).
  [[nodiscard]] teleop::Prediction prediction(std::size_t arm) const;
  /// Whether arm `arm` follows its master (has a start or its measured joints came).
  [[nodiscard]] bool started(std::size_t arm) const;

  // The robot side and the display (the GL thread).
  /// A delayed frame arrives at console time t. A good one (checkFrame) is what the next
  /// display() shows, and starts the arms that wait for their joints; otherwise the reason it was
  /// refused (counted in rejections()).
  FrameRejection receive(const DelayedFrame& frame, TimeNs t);
  [[nodiscard]] bool hasFrame() const { return shown_.has_value(); }
  /// A good frame has arrived that display() has not shown yet.
  [[nodiscard]] bool hasNewFrame() const { return shown_ && !shown_displayed_; }
  /// The newest good frame (what display() shows); sarpd::Error before any.
  [[nodiscard]] const DelayedFrame& shownFrame() const;
  /// Displays the newest good frame at console time t (again, if no new one came: only a new
  /// one goes to the tracker), `alerts` added to the HUD's (e.g. "ROBOT SIDE LOST 1.2 s").
  /// sarpd::Error before any good frame. The record is valid until the next display().
  const DisplayRecord& display(TimeNs t, std::span<const std::string> alerts = {});
  /// The last display: one eye (W x H) or both side by side (2W x H), CV_8UC3 BGR.
  [[nodiscard]] cv::Mat readEye(render::Eye eye);
  [[nodiscard]] cv::Mat readSideBySide();
  /// The compositor the displays are drawn with (to present them in a window).
  [[nodiscard]] render::StereoArRenderer& renderer() { return renderer_; }
  [[nodiscard]] const render::StereoArRenderer& renderer() const { return renderer_; }
  /// The tracker's latest results; nullopt when the console does not track.
  [[nodiscard]] std::optional<TrackerSnapshot> tracker() const;
  /// Waits for the tracker's worker to finish what it was given (asynchronous tracking).
  void finishTracking();

  /// Inputs refused so far: frames by reason, and master samples or targets.
  [[nodiscard]] RejectedInputs rejections() const;
  /// The events since the last call (at most the newest 1000 are kept).
  [[nodiscard]] std::vector<ConsoleEvent> takeEvents();

  // Live changes (a viewer's panel); each takes effect from the next input or display.
  /// The round trip d: the HUD's figure, the staleness, and the prediction a frame is compared
  /// with. Throws sarpd::Error naming the field.
  void setDelay(double delay_s);
  void setPrediction(bool on);
  /// Off: the overlay uses the calibrated hand-eye and the tracker gets no frames; on again, it
  /// resumes from its last state. No effect on a console built without tracking.
  void setTracking(bool on) { tracking_on_ = on; }
  [[nodiscard]] bool tracking() const { return tracker_ && tracking_on_; }
  /// Throws sarpd::Error naming the OpacityOptions field.
  void setOpacity(const teleop::OpacityOptions& opacity);
  [[nodiscard]] const ConsoleOptions& options() const { return config_.options; }

 private:
  struct Arm {
    ArmTeleop teleop;
    Pose T_cam_base_calibrated = Pose::Identity();
    std::optional<Pose> T_cam_base_external;  ///< setHandEye()'s
    std::string external_source;
    double off_prediction_m = 0.0;  ///< the shown frame's tip against its prediction
    std::optional<tracking::TrackStatus> last_tracking;  ///< for kTrackingChanged
  };
  /// What display() reads of the arms under the lock.
  struct ArmView {
    teleop::Prediction prediction;
    bool started = false;
    ArmState state;
    std::optional<Pose> T_cam_base_external;
    std::string external_source;
    double off_prediction_m = 0.0;
    std::optional<teleop::MappingStatus> mapping;        ///< the last master sample's verdict
    std::optional<teleop::SlaveResponseState> response;  ///< with the dynamic predictor
  };

  void event(TimeNs t, ConsoleEventKind kind, std::optional<std::size_t> arm, std::string text);
  /// An arm's input was refused at t: said, and held on the HUD for alert_hold_s.
  void refused(std::size_t arm, TimeNs t, const std::string& why);
  [[nodiscard]] std::vector<ArmView> armViews() const;
  /// The new frame to the tracker, when tracking is on and its rate allows; the latest results.
  std::optional<TrackerSnapshot> track(const DelayedFrame& frame, bool fresh,
                                       const std::vector<kinematics::PsmFk>& fk_measured,
                                       const geometry::Pose& T_cam_camref);
  /// Which camera the tools are drawn from (camera_view.hpp), and the images to draw them over:
  /// the frame's, or the frame's warped to the predicted camera. Moves `inputs` to the camera
  /// drawn from and fills rec.camera and the HUD's alerts.
  std::pair<cv::Mat, cv::Mat> chooseCamera(const DelayedFrame& frame, const FrameCamera& camera,
                                           std::span<render::ToolFrameInput> inputs,
                                           DisplayRecord& rec, render::HudInfo& hud);
  /// The predicted tools against the frame's depth (ConsoleOptions::tissue): the record's
  /// tissue fields, each tool's HUD line and alerts, and the renderer's occluder depth.
  void coverByTissue(const DelayedFrame& frame, std::span<const render::ToolFrameInput> inputs,
                     std::span<const kinematics::PsmFk> fk_measured, DisplayRecord& rec,
                     render::HudInfo& hud);
  [[nodiscard]] TimeNs halfDelay() const;
  [[nodiscard]] TimeNs tipHistory() const;

  ConsoleConfig config_;
  mutable std::mutex mutex_;  // guards arms_, events_ and the master-side counts
  std::vector<Arm> arms_;
  std::deque<ConsoleEvent> events_;
  render::StereoArRenderer renderer_;
  std::unique_ptr<TrackerRunner> tracker_;           ///< null when the console does not track
  std::optional<TissueOcclusion> tissue_;            ///< when ConsoleOptions::tissue is enabled
  std::optional<EcmViewpoint> ecm_;                  ///< when ConsoleConfig::ecm is given
  std::optional<ViewWarp> view_warp_;                ///< with an ECM and the predicted view
  std::optional<CameraPredictor> camera_predictor_;  ///< with an ECM (mutex_)
  std::size_t refused_camera_commands_ = 0;          ///< (mutex_)
  bool tracking_on_ = true;
  std::optional<TimeNs> last_tracked_stamp_;  ///< the last frame given to the tracker
  bool tracker_failure_said_ = false;

  std::optional<DelayedFrame> shown_;  ///< the newest good frame
  bool shown_displayed_ = false;
  DisplayRecord record_;
  std::optional<TimeNs> last_display_;
  double hud_fps_ = 0.0;
  std::array<std::size_t, kFrameRejectionCount> rejected_frames_{};
  std::optional<std::pair<TimeNs, FrameRejection>> last_frame_rejection_;
  std::optional<TimeNs> last_input_refusal_;
};

}  // namespace sarpd::console

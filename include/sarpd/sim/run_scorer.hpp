#pragma once

// The simulator's judge of a run (docs/metrics.md): an observer of what the console displayed
// (console::DisplayRecord) and of the truth of each frame, which reaches it on a channel of its
// own, never through the console. Per display it gives the frame's metrics: the tracker's tip
// and hand-eye errors against the true joints and hand-eye, the kinematics-only tip error, the
// occlusion; later, once the robot has taken the frame in which the commands behind a shown
// prediction had executed (d/2 after the display), the prediction's silhouette IoU and tip error
// against that frame's truth. The console never links to this.
//
// THREADING: needs a current GL context on the calling thread (the predicted silhouettes are
// drawn in the true scene), from construction to destruction.

#include <map>
#include <optional>
#include <vector>

#include <sarpd/console/display_record.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/world_meter.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

class RunScorer {
 public:
  /// `world`: the truth of the run (true hand-eyes, the rig the camera has, the scene's meshes).
  RunScorer(const WorldSetup& world, double delay_s);
  ~RunScorer();
  RunScorer(const RunScorer&) = delete;
  RunScorer& operator=(const RunScorer&) = delete;

  /// The console accepted a frame with this truth: the displays that follow show it.
  void accepted(const FrameTruth& truth);
  /// The console displayed `shown`: that frame's metrics (its prediction is scored later by
  /// score()); valid until the next call.
  FrameMetrics& displayed(const console::DisplayRecord& shown);
  /// A frame's truth arrived: scores the predictions whose commands the robot had executed when
  /// it took `frame` (shown at or before frame.stamp - d/2). A frame without truth (a real
  /// robot's: FrameTruth all empty) scores nothing and forgets those predictions; one with truth
  /// for another number of arms is a sarpd::Error.
  void score(const RobotFrame& frame);
  /// The round trip changed (when a prediction shown from now on executes).
  void setDelay(double delay_s);

  [[nodiscard]] const std::vector<FrameMetrics>& frames() const { return frames_; }
  /// How hard the world was, over the frames score() saw (world_meter.hpp).
  [[nodiscard]] WorldInfo world(std::uint64_t seed) const { return world_meter_.summary(seed); }
  /// The dynamic predictor's fit per tool, over the frames displayed(); empty when no display
  /// had one.
  [[nodiscard]] std::vector<PredictorToolInfo> predictorFit() const;
  /// The displays per status of the console's tissue depth (RunInfo::tissue_depth_displays);
  /// empty when every display had it off.
  [[nodiscard]] std::vector<std::pair<std::string, std::size_t>> tissueDepthDisplays() const;
  /// The displays per status of the frame's camera and of the view (a moving endoscope;
  /// RunInfo::frame_camera_displays, view_displays); empty for a fixed camera.
  [[nodiscard]] std::vector<std::pair<std::string, std::size_t>> frameCameraDisplays() const;
  [[nodiscard]] std::vector<std::pair<std::string, std::size_t>> viewDisplays() const;
  /// The predicted camera's response model over the displays with a predicted camera; nullopt
  /// when none had one (the setpoint predictor, a fixed camera).
  [[nodiscard]] std::optional<PredictorToolInfo> cameraPredictorFit() const;
  [[nodiscard]] std::vector<FrameMetrics> takeFrames() { return std::move(frames_); }

 private:
  struct Pending {
    std::size_t frame = 0;  ///< index into frames_
    std::vector<kinematics::PsmFk> fk;
    std::vector<Pose> T_cam_base;  ///< the hand-eye each tool was drawn with
    /// What the console judged behind tissue, per tool (ToolShown::behind_tissue_mask; empty:
    /// nothing judged).
    std::vector<cv::Mat> behind_tissue;
  };
  /// Per arm, the share of the true tool's silhouette the scene's tissue hides (0 without
  /// tissue); nullopt for a tool out of view, and for every tool when the scene has a flap (the
  /// scorer does not draw it).
  [[nodiscard]] std::vector<std::optional<double>> trueTissueCover(const FrameTruth& truth);
  /// Scores one prediction against a frame's truth: the IoU drawn on top, and the tissue's true
  /// cover and the visible-part IoU (docs/tissue.md).
  void scorePrediction(const Pending& pending, const FrameTruth& truth,
                       const std::vector<std::optional<double>>& true_cover);

  WorldSetup world_;
  TimeNs half_delay_ = 0;
  std::vector<kinematics::Psm> psms_;               ///< the console's kinematics
  std::vector<kinematics::Psm> true_psms_;          ///< the robot's (its kinematic errors)
  std::optional<camera::CameraModel> camera_true_;  ///< the camera's, when not the calibrated one
  std::vector<std::vector<kinematics::ToolKeypoint>> keypoints_;  ///< the tracker's, per arm
  EndoscopeRenderer mask_camera_;
  FrameTruth shown_truth_;
  std::multimap<TimeNs, Pending> pending_;  ///< keyed by the execution time on the robot
  std::vector<FrameMetrics> frames_;
  WorldMeter world_meter_;
  struct PredictorTally {
    std::size_t displayed = 0;
    std::size_t dynamic = 0;
    std::optional<teleop::SlaveResponseState> last;
  };
  std::vector<PredictorTally> predictor_;  ///< per arm
  PredictorTally camera_predictor_;        ///< the displays with a predicted camera
  std::map<console::TissueDepthStatus, std::size_t> tissue_depth_;  ///< displays per status
  std::map<console::FrameCameraStatus, std::size_t> frame_camera_;  ///< likewise
  std::map<console::ViewStatus, std::size_t> view_;                 ///< likewise
};

}  // namespace sarpd::sim

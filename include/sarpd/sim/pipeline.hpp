#pragma once

// The predictive-display loop end to end (docs/world.md, docs/metrics.md, issue 5), for `sarpd
// demo` and `sarpd replay`:
//
//   console: commands (scripted operator -> TeleopMapping, recorded targets, or a dataset's)
//            -> Predictor per arm -> DelayChannel d/2 ->
//   robot:   SimulatedRobot (SimulatedPsm per arm, the endoscope drawing the TRUE scene) or a
//            dataset's recorded frames -> DelayChannel d/2 back (images and joints stamped
//            together) ->
//   console: StereoArRenderer draws the predicted tools (calibrated hand-eye) over the delayed
//            images with the opacity of eq. 7-8 and a HUD; the metrics score each prediction.
//
// Two drivers run the same stages (console::Console, RobotSide, and the RunScorer that judges
// what the console shows against the truth): runLockstep (lockstep_pipeline.hpp) on a simulated
// clock, deterministic for a seed, and runRealtime (realtime_pipeline.hpp) with a thread per side
// on the wall clock.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/console/console_config.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/fault_metrics.hpp>
#include <sarpd/sim/fault_schedule.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/occlusion.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/tissue_fold.hpp>
#include <sarpd/sim/world_setup.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::sim {

struct PipelineOptions {
  std::string scenario = "peg-transfer";  ///< scenarioNames(); ignored with a dataset
  double delay_s = 1.0;                   ///< round trip d; each direction delays d/2 (eq. 3)
  /// Console seconds to run. davinci-replay and a dataset: at most their own length.
  double duration_s = 30.0;
  std::uint64_t seed = 1;          ///< operator variation, hand-eye error directions, noise
  double frame_rate_hz = 30.0;     ///< endoscope and display frame rate
  double control_rate_hz = 100.0;  ///< the master sample rate
  /// The calibrated hand-eye differs from the true one by this much (translation, rotation; the
  /// directions are drawn from `seed`, one per arm). 0/0: exact. Ignored with a dataset.
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  /// The true wrist joints differ from the measured ones by up to this much (ScenarioOptions).
  /// Ignored with a dataset (its ground truth holds the true joints).
  double wrist_offset_deg = 0.5;
  /// The endoscope's image size (ScenarioOptions::image_width); 0 x 0: the calibration's.
  int image_width = 0;
  int image_height = 0;
  bool prediction = true;  ///< false: the display shows the delayed images only
  /// What the console predicts: the setpoint (the paper's) or the slave's measured joints.
  teleop::PredictorModel predictor = teleop::PredictorModel::kSetpoint;
  /// The tracker corrects the hand-eye (false: the console uses the calibration).
  bool tracking = true;
  tracking::TrackingEyes tracking_eyes = tracking::TrackingEyes::kStereo;
  /// The tracker's region-based search for tools its keypoints miss (HandEyeTrackerOptions).
  bool tracking_acquisition = true;
  /// The tracker's solve over the last seconds' keypoints (HandEyeTrackerOptions::window).
  bool tracking_window_solve = true;
  /// The console's depth of what lies in front of the predicted tools (issue 31).
  console::TissueOcclusionOptions tissue;
  /// A fold of tissue over part of the board (ScenarioOptions::tissue_fold).
  std::optional<TissueFoldShape> tissue_fold;
  /// The endoscope: fixed, or moved by the scripted camera control (ScenarioOptions::ecm).
  EcmMode ecm = EcmMode::kFixed;
  /// With a moving camera, the tools drawn from the predicted camera over the warped images, or
  /// in the delayed image's camera (the paper's; console::CameraViewOptions).
  console::CameraView view = console::CameraView::kPredicted;
  /// Frames in the first warmup_s of display time are kept but left out of the summary.
  double warmup_s = 1.0;
  /// OpenCV stereo calibration of the endoscope (T in mm), e.g. data/davinci-tooltrack/.
  /// Not used with a dataset (it has its own rig).
  std::filesystem::path calibration;
  /// A dataset folder (docs/datasets.md): the robot side replays it, the console sends its
  /// commands; scenario, seed, hand-eye and rates come from the dataset.
  std::filesystem::path dataset;
  /// Calibrated hand-eyes for the console instead of the scenario's or dataset's
  /// (setCalibratedHandEyes).
  std::vector<ArmHandEye> calibrated_handeyes;
  /// The simulated world: nominal or realistic (ScenarioOptions::world). Ignored with a dataset.
  WorldOptions world;
  /// Tools hidden behind a flap of tissue for a while (occlusion.hpp); the simulated robot only.
  std::vector<OcclusionWindow> occlusions;
  /// Faults in the link, the camera, the encoders and the master (fault_schedule.hpp, `--faults`).
  /// The run must last until 1.5 s after the last one reaches the console, to time its recovery.
  FaultSchedule faults;

  /// Throws sarpd::Error::inOptions("PipelineOptions", field, ...).
  void validate() const;
};

struct PipelineResult {
  std::vector<FrameMetrics> frames;  ///< one per displayed frame, in display order
  MetricsSummary summary;
  RunInfo run;
  TimingInfo timing;
  /// What the faults did and how the console took them; empty without a schedule.
  std::optional<FaultSummary> faults;
};

/// Called for each displayed frame with the composed video image and the fraction of the run done.
using FrameSink = std::function<void(const cv::Mat& video_frame, double progress)>;

/// What a run is made of, built once from the options (reading the dataset or the scenario's
/// files): both drivers make their stages from it.
struct PipelineParts {
  WorldSetup world;  ///< the truth: the robot side's and the scorer's
  /// The arms as the console knows them (calibrated hand-eyes, mappings, starts).
  std::vector<console::ConsoleArm> console_arms;
  RunInfo run;
  TimeNs end = 0;  ///< the console runs from 0 to end inclusive
  double frame_rate_hz = 30.0;
  double control_rate_hz = 100.0;
  TimeNs half_delay = 0;
  /// The options' schedule, its occlusion's arm resolved (the drivers apply the link, camera and
  /// encoder faults; make_commands and make_robot already include the master's and the
  /// occlusions).
  FaultSchedule faults;
  std::function<std::unique_ptr<CommandSource>()> make_commands;
  /// Needs a current GL context on the calling thread (the simulator renders).
  std::function<std::unique_ptr<RobotSide>()> make_robot;
};

/// Validates the options and builds the parts (sarpd::Error for bad options or files).
[[nodiscard]] PipelineParts makePipelineParts(const PipelineOptions& options);

}  // namespace sarpd::sim

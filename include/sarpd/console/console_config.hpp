#pragma once

// What a console knows before the first message (docs/architecture.md): the arms with their
// kinematics, calibrated hand-eyes and teleop mappings, the stereo rig, and the options. Nothing in
// it is something a real console could not know: no true hand-eye, no true lens, no scene. A
// simulator builds one from its world (sim::consoleConfig); sarpd_console from its parameters and
// files.

#include <optional>
#include <string>
#include <vector>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/console/camera_view.hpp>
#include <sarpd/console/frame_check.hpp>
#include <sarpd/console/tissue_occlusion.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::console {

using geometry::Pose;

/// Where an arm is when the session starts, when the console knows it beforehand (a simulated
/// run that starts both sides together). The mapping follows from T_base_tip, the setpoint the
/// slave holds; the predictor starts at q.
struct ArmStart {
  kinematics::PsmJoints q{};
  double jaw = 0.0;
  Pose T_base_tip = Pose::Identity();
};

struct ConsoleArm {
  std::string name;                               ///< dVRK's name, e.g. "PSM1"
  std::string arm_model = "PSM-Classic";          ///< kinematics::builtinArm name
  std::string tool_model = "LND400006";           ///< kinematics::builtinTool name
  Pose T_cam_base_calibrated = Pose::Identity();  ///< the hand-eye calibration of this arm
  teleop::TeleopMappingOptions mapping;           ///< its master's mapping (eq. 1-2)
  /// nullopt: the arm waits for its first measured joints, which it then follows from (dVRK's
  /// teleop engages from the current poses), and again after Console::resync().
  std::optional<ArmStart> start;

  /// The kinematics of arm_model + tool_model (sarpd::Error for an unknown name).
  [[nodiscard]] kinematics::Psm psm() const;
};

struct ConsoleOptions {
  double delay_s = 1.0;    ///< round trip d: the HUD's figure and when a prediction executes
  bool prediction = true;  ///< false: the display shows the delayed images only
  /// The console's own tracker corrects each arm's hand-eye on the delayed frames. false: the
  /// calibration, or a hand-eye given by setHandEye() (a tracker elsewhere).
  bool tracking = true;
  tracking::TrackingEyes tracking_eyes = tracking::TrackingEyes::kStereo;
  /// The tracker's region-based search for tools its keypoints miss.
  bool tracking_acquisition = true;
  /// The tracker's solve over the last seconds' keypoints.
  bool tracking_window_solve = true;
  /// On a worker thread with the newest frame (on the wall clock: tracking never holds the
  /// display back), or at once on the display's thread (lock-step: deterministic).
  bool asynchronous_tracking = false;
  /// The most frames a second given to the tracker (0: every new frame). The error it corrects
  /// changes slowly; on a small machine the cores it leaves free are the display's.
  double tracking_rate_hz = 0.0;
  teleop::PredictorOptions predictor;
  teleop::OpacityOptions opacity;  ///< eq. 7-8
  FrameCheckOptions frame_check;
  /// Tissue in front of the predicted tools, from the delayed stereo pair (issue 31).
  TissueOcclusionOptions tissue;
  /// The moving endoscope (ConsoleConfig::ecm): which camera the tools are drawn from.
  CameraViewOptions camera;
  /// The HUD marks the video stale, and every overlay uncertain, when the frame shown is older
  /// than d/2 + this: three frame periods at 30 Hz, above the jitter of a healthy link.
  double stale_after_s = 0.1;
  /// A new frame whose joints put an arm's tip further than this from where the prediction made
  /// for that moment put it marks the arm uncertain: the robot is not doing what was predicted.
  double follow_tolerance_m = 0.005;
  /// An alert for a rejected frame or command stays on the HUD this long after the last one.
  double alert_hold_s = 1.0;

  /// Throws sarpd::Error::inOptions("ConsoleOptions", field, ...).
  void validate() const;
  /// The tracker's options these give (the search's share of a worker's time capped).
  [[nodiscard]] tracking::HandEyeTrackerOptions trackerOptions() const;
};

struct ConsoleConfig {
  std::vector<ConsoleArm> arms;
  camera::StereoRig rig;
  ConsoleOptions options;
  /// The endoscope's arm, when the camera moves (issue 31): the frames' ECM joints give their
  /// camera, camera() commands it. None: a fixed camera, the arms' hand-eyes in it.
  std::optional<ConsoleEcm> ecm;

  /// At least one arm, unique names, known models, finite hand-eyes, a valid rig and options;
  /// throws sarpd::Error naming the arm or field.
  void validate() const;
  [[nodiscard]] std::vector<std::string> armNames() const;
};

}  // namespace sarpd::console

#pragma once

// What the console showed in one displayed frame, as plain data: per arm, the predicted tool it
// drew and with which hand-eye, the joints of the image under it, the opacity, the tracker's
// status and whether the overlay could be trusted. A simulator scores these against its truth
// (sim::RunScorer); a ROS node publishes what it needs of them.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/console/camera_view.hpp>
#include <sarpd/console/console_status.hpp>
#include <sarpd/console/tissue_occlusion.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/tracking/track_status.hpp>

namespace sarpd::console {

struct ToolShown {
  OverlayState overlay = OverlayState::kShown;
  /// The FK of the prediction drawn (at the prediction's joints and jaw).
  kinematics::PsmFk fk_predicted;
  /// The hand-eye in the shown frame's camera (the tracker's, the calibration's or the one given)
  /// and the one the tool was drawn with: the same but in the predicted view, where it is in the
  /// predicted camera (DisplayRecord::camera).
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  geometry::Pose T_cam_base_drawn = geometry::Pose::Identity();
  /// The calibrated hand-eye in the shown frame's camera (the calibration itself for a fixed
  /// camera).
  geometry::Pose T_cam_base_calibrated = geometry::Pose::Identity();
  HandEyeSource source = HandEyeSource::kCalibration;
  /// The FK of the joints that came with the image shown, and its tip: what the image shows,
  /// as the console knows it, which eq. 7-8's opacity compares the prediction with.
  kinematics::PsmFk fk_measured;
  geometry::Pose T_base_tip_shown = geometry::Pose::Identity();
  std::optional<double> opacity;  ///< eq. 7-8; nullopt when the prediction is off
  /// The console's tracker's status and confidence; nullopt when it does not track.
  std::optional<tracking::TrackStatus> tracking;
  double tracking_confidence = 0.0;
  Uncertainty uncertainty = Uncertainty::kNone;
  /// The robot's state of the arm when the frame was shown.
  ArmState state;
  /// What the prediction drawn is: the setpoint's, or the dynamic model's (--predictor).
  teleop::PredictorModel predictor_model = teleop::PredictorModel::kSetpoint;
  /// The dynamic model's fit; nullopt with the setpoint predictor.
  std::optional<teleop::SlaveResponseState> response;
  /// The share of the predicted tool's pixels judged behind tissue, and where (CV_8UC1 at
  /// DisplayRecord::tissue_scale, 255 = behind); nullopt when the depth was not measured or the
  /// tool was not tested (tissue_occlusion.hpp).
  std::optional<double> behind_tissue_share;
  cv::Mat behind_tissue_mask;
};

/// The camera of a display (a moving endoscope, issue 31).
struct CameraShown {
  FrameCameraStatus frame = FrameCameraStatus::kFixed;  ///< the shown frame's camera
  ViewStatus view = ViewStatus::kDelayed;               ///< the camera the tools were drawn from
  double ahead_m = 0.0;  ///< the predicted camera from the frame's (ViewChoice)
  double ahead_rad = 0.0;
  /// The warp's depth, and the share of the view the delayed cameras did not see (kPredicted).
  std::optional<ViewDepthStatus> depth;
  double no_data_share = 0.0;
  double warp_time_s = 0.0;  ///< depth and warp (wall clock)
  /// Where the predicted camera came from (CameraPredictor): the command, or the ECM's response
  /// model; and that model's fit (--predictor dynamic only).
  teleop::PredictorModel predictor_model = teleop::PredictorModel::kSetpoint;
  std::optional<teleop::SlaveResponseState> response;
};

struct DisplayRecord {
  teleop::TimeNs t = 0;            ///< the console's time of the display
  std::uint64_t frame_index = 0;   ///< the frame shown
  teleop::TimeNs frame_stamp = 0;  ///< when the robot took it
  bool repeated = false;           ///< the frame was shown before (no good new one had come)
  bool stale = false;              ///< older than d/2 + stale_after_s: the HUD says so
  /// 1 / (time since the previous display) on the console's clock; nullopt for the first.
  std::optional<double> display_fps;
  double render_time_s = 0.0;  ///< uploading the images and drawing both eyes (wall clock)
  /// The prediction was drawn (ConsoleOptions::prediction at the time).
  bool prediction = true;
  std::vector<ToolShown> tools;  ///< one per arm, in the config's order
  /// Tissue in front of the tools (ConsoleOptions::tissue): what the depth gave, the share of
  /// its region with a depth, the scale of its pixels, and its cost (wall clock).
  TissueDepthStatus tissue_depth = TissueDepthStatus::kOff;
  double tissue_valid_share = 0.0;
  double tissue_scale = 1.0;
  double tissue_time_s = 0.0;
  CameraShown camera;
};

}  // namespace sarpd::console

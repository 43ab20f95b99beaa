#pragma once

// What sarpd_console knows before the first message (docs/ros.md): a console::ConsoleConfig of
// the arms, their kinematics and CALIBRATED hand-eyes, each arm's teleop mapping and the stereo
// rig, from its parameters:
//   simulated (~scenario: peg-transfer): the arms of the same world as sarpd_sim with the same
//     ~seed and errors, as its console knows them (console::ConsoleArm has no true hand-eye);
//   a real dVRK (~scenario: ""): ~arms, ~arm_models, ~tool_models, the rig from
//     ~stereo_calibration (OpenCV file, T in mm) or ~left_camera_info + ~right_camera_info
//     (camera_calibration's YAML), one hand-eye per arm in ~handeye_files (sarpd's YAML or a
//     dvrk_camera_registration JSON), ~scale.
// Every arm waits for its first measured joints, as dVRK's teleop engages from the current poses.

#include <ros/ros.h>
#include <string>
#include <vector>

#include <sarpd/console/console_config.hpp>
#include <sarpd/ros/session_recording.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::ros1 {

/// The arms and the rig (options left at their defaults, for the node to set). Throws
/// sarpd::Error naming the parameter or file at fault.
[[nodiscard]] console::ConsoleConfig consoleConfig(const ::ros::NodeHandle& pnh);

/// A real dVRK's rig: ~stereo_calibration (OpenCV file, T in mm) or ~left_camera_info and
/// ~right_camera_info (camera_calibration's YAML).
[[nodiscard]] camera::StereoRig rigFromParams(const ::ros::NodeHandle& pnh);

/// The simulated world's parameters, shared by sarpd_sim and a simulated console or tracker (the
/// same values give the same world): ~scenario, ~seed, ~handeye_error_mm, ~handeye_error_deg,
/// ~wrist_offset_deg, ~calibration, ~image_width, ~image_height, ~world (nominal or realistic:
/// its effects as sarpd demo draws them by default).
[[nodiscard]] sim::ScenarioOptions scenarioOptions(const ::ros::NodeHandle& pnh,
                                                   const std::string& scenario);

/// A recording's options (session_recording.hpp): ~recorded_delay_s (the recorded session's one
/// way delay), ~frame_rate_hz, ~control_rate_hz, ~image_format (png or jpg).
[[nodiscard]] SessionRecordingOptions recordingOptions(const ::ros::NodeHandle& pnh);

/// ~tracking_eyes: stereo (default) or mono.
[[nodiscard]] tracking::TrackingEyes trackingEyes(const ::ros::NodeHandle& pnh);

}  // namespace sarpd::ros1

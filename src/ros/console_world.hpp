#pragma once

// What sarpd_console knows before the first message (docs/ros.md): the arms, their kinematics and
// CALIBRATED hand-eyes, the stereo rig, and each arm's teleop mapping, from its parameters:
//   simulated (~scenario: peg-transfer): the same world as sarpd_sim with the same ~seed and
//     errors; only the calibrated hand-eyes are used, as a console knows no truth;
//   a real dVRK (~scenario: ""): ~arms, ~arm_models, ~tool_models, the rig from
//     ~stereo_calibration (OpenCV file, T in mm) or ~left_camera_info + ~right_camera_info
//     (camera_calibration's YAML), one hand-eye YAML per arm in ~handeye_files, ~scale.

#include <ros/ros.h>
#include <string>
#include <vector>

#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/world_setup.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::ros1 {

struct ConsoleWorld {
  sim::WorldSetup world;
  std::vector<teleop::TeleopMappingOptions> mappings;  ///< one per arm
};

/// Throws sarpd::Error naming the parameter or file at fault.
[[nodiscard]] ConsoleWorld consoleWorld(const ::ros::NodeHandle& pnh);

/// The simulated world's parameters, shared by sarpd_sim and a simulated console or tracker (the
/// same values give the same world): ~scenario, ~seed, ~handeye_error_mm, ~handeye_error_deg,
/// ~wrist_offset_deg, ~calibration, ~image_width, ~image_height.
[[nodiscard]] sim::ScenarioOptions scenarioOptions(const ::ros::NodeHandle& pnh,
                                                   const std::string& scenario);

/// ~tracking_eyes: stereo (default) or mono.
[[nodiscard]] tracking::TrackingEyes trackingEyes(const ::ros::NodeHandle& pnh);

}  // namespace sarpd::ros1

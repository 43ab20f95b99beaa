#include "console_world.hpp"

#include <fmt/format.h>

#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/camera/camera_info_yaml.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/sim/scenario.hpp>

namespace sarpd::ros1 {

camera::StereoRig rigFromParams(const ::ros::NodeHandle& pnh) {
  const std::string stereo = param<std::string>(pnh, "stereo_calibration", "");
  const std::string left = param<std::string>(pnh, "left_camera_info", "");
  const std::string right = param<std::string>(pnh, "right_camera_info", "");
  if (!stereo.empty() && (!left.empty() || !right.empty()))
    throw Error(
        "parameters ~stereo_calibration and ~left_camera_info/~right_camera_info: give "
        "one or the other");
  if (!stereo.empty()) return camera::readOpenCvStereoCalibration(stereo, 1e-3);
  if (left.empty() || right.empty())
    throw Error(
        "no stereo calibration: set ~stereo_calibration (OpenCV file, T in mm) or both "
        "~left_camera_info and ~right_camera_info (camera_calibration's YAML)");
  return camera::stereoRigFromCameraInfos(camera::readCameraInfoYaml(left),
                                          camera::readCameraInfoYaml(right));
}

namespace {

console::ConsoleConfig simulatedConfig(const ::ros::NodeHandle& pnh, const std::string& scenario) {
  const sim::Scenario s = sim::makeScenario(scenarioOptions(pnh, scenario));
  if (!s.peg_transfer)
    throw Error(fmt::format("parameter ~scenario: '{}' has no masters to follow", scenario));
  console::ConsoleConfig out;
  out.rig = s.world.rig_calibrated;
  out.arms = s.consoleArms();
  // On ROS the two sides start apart: each arm starts from the robot's measured joints.
  for (console::ConsoleArm& arm : out.arms)
    arm.start.reset();
  return out;
}

std::vector<std::string> perArm(const ::ros::NodeHandle& pnh, const std::string& name,
                                std::size_t arms, const std::string& fallback) {
  std::vector<std::string> v = stringList(pnh, name, std::vector<std::string>(arms, fallback));
  if (v.size() == 1 && arms > 1) v.resize(arms, v.front());
  if (v.size() != arms)
    throw Error(fmt::format("parameter ~{}: {} entries for {} arms", name, v.size(), arms));
  return v;
}

console::ConsoleConfig dvrkConfig(const ::ros::NodeHandle& pnh) {
  const std::vector<std::string> names = stringList(pnh, "arms", {});
  if (names.empty()) throw Error("parameter ~arms: name the PSMs, e.g. [PSM1, PSM2]");
  const std::vector<std::string> arm_models =
      perArm(pnh, "arm_models", names.size(), "PSM-Classic");
  const std::vector<std::string> tool_models =
      perArm(pnh, "tool_models", names.size(), "LND400006");
  const std::vector<std::string> handeyes = stringList(pnh, "handeye_files", {});
  if (handeyes.size() != names.size())
    throw Error(
        fmt::format("parameter ~handeye_files: {} files for {} arms (one hand-eye per arm: "
                    "the YAML of `sarpd calibrate handeye` or a dvrk_camera_registration JSON)",
                    handeyes.size(), names.size()));
  const double scale = param<double>(pnh, "scale", 0.2);
  console::ConsoleConfig out;
  out.rig = rigFromParams(pnh);
  out.rig.validate();
  for (std::size_t a = 0; a < names.size(); ++a) {
    const calibration::HandEyeFile file = calibration::readHandEyeFile(handeyes[a], names[a]);
    if (file.arm != names[a])
      throw Error(fmt::format("{}: the hand-eye of {}, but ~arms[{}] is {}", handeyes[a], file.arm,
                              a, names[a]));
    console::ConsoleArm arm;
    arm.name = names[a];
    arm.arm_model = arm_models[a];
    arm.tool_model = tool_models[a];
    arm.T_cam_base_calibrated = file.T_cam_base;
    (void)arm.psm();  // an unknown model is an error now, not at the first frame
    arm.mapping.scale = scale;
    arm.mapping.R_base_cam = file.T_cam_base.linear().transpose();
    arm.mapping.validate();
    out.arms.push_back(arm);
  }
  return out;
}

}  // namespace

sim::ScenarioOptions scenarioOptions(const ::ros::NodeHandle& pnh, const std::string& scenario) {
  sim::ScenarioOptions o;
  o.name = scenario;
  o.seed = unsignedParam(pnh, "seed", o.seed);
  o.handeye_error_mm = param<double>(pnh, "handeye_error_mm", o.handeye_error_mm);
  o.handeye_error_deg = param<double>(pnh, "handeye_error_deg", o.handeye_error_deg);
  o.wrist_offset_deg = param<double>(pnh, "wrist_offset_deg", o.wrist_offset_deg);
  o.calibration = param<std::string>(pnh, "calibration", sarpd::davinciCalibrationFile());
  o.image_width = param<int>(pnh, "image_width", 0);
  o.image_height = param<int>(pnh, "image_height", 0);
  o.world.kind =
      sim::worldKindFromName(param<std::string>(pnh, "world", "nominal"), "parameter ~world");
  o.world.image_mode = sim::imageModeFromName(param<std::string>(pnh, "image_mode", "colour"),
                                              "parameter ~image_mode");
  return o;
}

SessionRecordingOptions recordingOptions(const ::ros::NodeHandle& pnh) {
  SessionRecordingOptions o;
  o.recorded_delay_s = param<double>(pnh, "recorded_delay_s", o.recorded_delay_s);
  o.frame_rate_hz = param<double>(pnh, "frame_rate_hz", o.frame_rate_hz);
  o.control_rate_hz = param<double>(pnh, "control_rate_hz", o.control_rate_hz);
  o.writer.image_format = param<std::string>(pnh, "image_format", o.writer.image_format);
  try {
    o.validate();
  } catch (const Error& e) {
    throw Error(
        fmt::format("parameters ~recorded_delay_s, ~frame_rate_hz, ~control_rate_hz, "
                    "~image_format: {}",
                    e.what()));
  }
  return o;
}

tracking::TrackingEyes trackingEyes(const ::ros::NodeHandle& pnh) {
  const std::string eyes = param<std::string>(pnh, "tracking_eyes", "stereo");
  if (eyes != "stereo" && eyes != "mono")
    throw Error(fmt::format("parameter ~tracking_eyes: '{}', expected stereo or mono", eyes));
  return eyes == "mono" ? tracking::TrackingEyes::kMono : tracking::TrackingEyes::kStereo;
}

console::ConsoleConfig consoleConfig(const ::ros::NodeHandle& pnh) {
  const std::string scenario = param<std::string>(pnh, "scenario", "");
  return scenario.empty() ? dvrkConfig(pnh) : simulatedConfig(pnh, scenario);
}

}  // namespace sarpd::ros1

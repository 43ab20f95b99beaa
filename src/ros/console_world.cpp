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

namespace {

ConsoleWorld simulatedWorld(const ::ros::NodeHandle& pnh, const std::string& scenario) {
  sim::Scenario s = sim::makeScenario(scenarioOptions(pnh, scenario));
  if (!s.peg_transfer)
    throw Error(fmt::format("parameter ~scenario: '{}' has no masters to follow", scenario));
  ConsoleWorld out;
  out.world = std::move(s.world);
  for (const sim::ArmSetup& arm : out.world.arms) {
    // What the console may know of the simulated world: its calibration, not the truth.
    const auto& setup = s.peg_transfer->setup();
    const auto it = std::find_if(setup.arms.begin(), setup.arms.end(),
                                 [&](const auto& a) { return a.name == arm.name; });
    if (it == setup.arms.end())
      throw Error(fmt::format("the scenario has no teleop mapping for {}", arm.name));
    out.mappings.push_back(it->mapping);
  }
  for (sim::ArmSetup& arm : out.world.arms)
    arm.T_cam_base_true = arm.T_cam_base_calibrated;
  return out;
}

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

std::vector<std::string> perArm(const ::ros::NodeHandle& pnh, const std::string& name,
                                std::size_t arms, const std::string& fallback) {
  std::vector<std::string> v = stringList(pnh, name, std::vector<std::string>(arms, fallback));
  if (v.size() == 1 && arms > 1) v.resize(arms, v.front());
  if (v.size() != arms)
    throw Error(fmt::format("parameter ~{}: {} entries for {} arms", name, v.size(), arms));
  return v;
}

ConsoleWorld dvrkWorld(const ::ros::NodeHandle& pnh) {
  const std::vector<std::string> names = stringList(pnh, "arms", {});
  if (names.empty()) throw Error("parameter ~arms: name the PSMs, e.g. [PSM1, PSM2]");
  const std::vector<std::string> arm_models =
      perArm(pnh, "arm_models", names.size(), "PSM-Classic");
  const std::vector<std::string> tool_models =
      perArm(pnh, "tool_models", names.size(), "LND400006");
  const std::vector<std::string> handeyes = stringList(pnh, "handeye_files", {});
  if (handeyes.size() != names.size())
    throw Error(
        fmt::format("parameter ~handeye_files: {} files for {} arms (one hand-eye YAML "
                    "per arm, from `sarpd calibrate handeye`)",
                    handeyes.size(), names.size()));
  const double scale = param<double>(pnh, "scale", 0.2);
  ConsoleWorld out;
  out.world.scenario = "dvrk";
  out.world.rig = rigFromParams(pnh);
  out.world.rig.validate();
  for (std::size_t a = 0; a < names.size(); ++a) {
    const calibration::HandEyeFile file = calibration::readHandEyeYaml(handeyes[a]);
    if (file.arm != names[a])
      throw Error(fmt::format("{}: the hand-eye of {}, but ~arms[{}] is {}", handeyes[a], file.arm,
                              a, names[a]));
    sim::ArmSetup arm;
    arm.name = names[a];
    arm.arm_model = arm_models[a];
    arm.tool_model = tool_models[a];
    arm.T_cam_base_calibrated = file.T_cam_base;
    arm.T_cam_base_true = file.T_cam_base;
    (void)arm.psm();  // an unknown model is an error now, not at the first frame
    out.world.arms.push_back(arm);
    teleop::TeleopMappingOptions m;
    m.scale = scale;
    m.R_base_cam = file.T_cam_base.linear().transpose();
    m.validate();
    out.mappings.push_back(m);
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
  return o;
}

tracking::TrackingEyes trackingEyes(const ::ros::NodeHandle& pnh) {
  const std::string eyes = param<std::string>(pnh, "tracking_eyes", "stereo");
  if (eyes != "stereo" && eyes != "mono")
    throw Error(fmt::format("parameter ~tracking_eyes: '{}', expected stereo or mono", eyes));
  return eyes == "mono" ? tracking::TrackingEyes::kMono : tracking::TrackingEyes::kStereo;
}

ConsoleWorld consoleWorld(const ::ros::NodeHandle& pnh) {
  const std::string scenario = param<std::string>(pnh, "scenario", "");
  return scenario.empty() ? dvrkWorld(pnh) : simulatedWorld(pnh, scenario);
}

}  // namespace sarpd::ros1

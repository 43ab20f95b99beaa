// The world options shared by `sarpd demo` and `sarpd sim record` (world_args.hpp).

#include "world_args.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/common/error.hpp>

#include "commands.hpp"

namespace sarpd::apps {

void WorldArgs::check() const {
  const auto& names = sim::scenarioNames();
  if (std::find(names.begin(), names.end(), scenario) == names.end())
    throw Error(fmt::format("--scenario: unknown scenario '{}'; expected one of: {}", scenario,
                            fmt::join(names, ", ")));
  if (!std::isfinite(duration_s) || duration_s <= 0.0)
    throw Error(fmt::format("--duration: must be > 0 seconds, got {}", duration_s));
  if (!image_size.empty()) (void)parseSize(image_size, "--image-size");
  (void)sim::worldKindFromName(world_name, "--world");
  (void)sim::imageModeFromName(image_mode, "--image-mode");
  (void)sim::backgroundChoiceFromName(background, "--background");
  (void)sim::instrumentsFromName(instruments, "--instruments");
}

sim::WorldOptions WorldArgs::worldOptions() const {
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  sim::WorldOptions o;
  o.kind = sim::worldKindFromName(world_name, "--world");
  o.image_mode = sim::imageModeFromName(image_mode, "--image-mode");
  o.slave_dynamics = !no_slave_dynamics;
  o.kinematic_errors = !no_kinematic_errors;
  o.lens_errors = !no_lens_errors;
  o.look.enabled = !no_look;
  o.look.background = sim::backgroundChoiceFromName(background, "--background");
  o.look.haze = !no_haze;
  o.look.jpeg = !no_jpeg;
  o.look.auto_exposure = !no_auto_exposure;
  o.look.motion_blur = !no_motion_blur;
  o.instruments = sim::instrumentsFromName(instruments, "--instruments");
  o.kinematics.joint_offset_max_rad = joint_offset_max_deg * kRadPerDeg;
  o.kinematics.length_max_m = 1e-3 * link_error_max_mm;
  o.kinematics.insertion_scale_max = 1e-2 * insertion_scale_max_pct;
  o.kinematics.wrist_coupling_max = wrist_coupling_max;
  o.kinematics.wrist_backlash_rad = wrist_backlash_deg * kRadPerDeg;
  o.dynamics_spread = dynamics_spread;
  o.lens.focal_scale_max = 1e-2 * focal_error_pct;
  o.lens.k1_max = k1_error;
  o.lens.baseline_max_m = 1e-3 * baseline_error_mm;
  return o;
}

sim::ScenarioOptions WorldArgs::scenarioOptions() const {
  sim::ScenarioOptions o;
  o.name = scenario;
  o.seed = seed;
  o.handeye_error_mm = handeye_error_mm;
  o.handeye_error_deg = handeye_error_deg;
  o.wrist_offset_deg = wrist_offset_deg;
  if (!image_size.empty()) {
    const cv::Size size = parseSize(image_size, "--image-size");
    o.image_width = size.width;
    o.image_height = size.height;
  }
  o.calibration = calibration;
  o.calibrated_handeyes = readArmHandEyes(handeye_files);
  o.world = worldOptions();
  if (tissue_fold) o.tissue_fold = sim::TissueFoldShape{};
  o.ecm = sim::ecmModeFromName(ecm, "--ecm");
  return o;
}

std::vector<sim::ArmHandEye> readArmHandEyes(const std::vector<std::string>& files) {
  std::vector<sim::ArmHandEye> out;
  for (const std::string& given : files) {
    // ARM=FILE.json: a dvrk_camera_registration JSON, which does not name its arm.
    const auto eq = given.find('=');
    const std::string arm = eq == std::string::npos ? "" : given.substr(0, eq);
    const std::string f = eq == std::string::npos ? given : given.substr(eq + 1);
    calibration::HandEyeFile file;
    try {
      if (std::filesystem::path(f).extension() == ".json" && arm.empty())
        throw Error(fmt::format("{}: a dVRK registration names no arm: give it as ARM={}", f, f));
      file = calibration::readHandEyeFile(f, arm);
      if (!arm.empty() && file.arm != arm)
        throw Error(fmt::format("{}: the hand-eye of {}, given as {}'s", f, file.arm, arm));
    } catch (const Error& e) {
      throw Error(fmt::format("--handeye: {}", e.what()));
    }
    for (const sim::ArmHandEye& h : out)
      if (h.arm == file.arm)
        throw Error(fmt::format("--handeye: two files for arm {} ({} is the second)", file.arm, f));
    out.push_back({file.arm, file.T_cam_base});
  }
  return out;
}

void addHandEyeOption(CLI::App& command, std::vector<std::string>& files) {
  command.add_option("--handeye", files,
                     "an arm's hand-eye for the console to use instead of its calibration, once "
                     "per arm: the YAML of sarpd calibrate handeye, or ARM=FILE.json for a "
                     "dvrk_camera_registration JSON (its -open-cv file)");
}

namespace {

/// The realistic world's options (docs/world.md): its effects, each switchable, and their sizes.
void addRealisticWorldOptions(CLI::App& command, WorldArgs& args) {
  const std::string group = "Realistic world (--world realistic; docs/world.md)";
  const auto option = [&](const char* name, double& value, double lo, double hi, const char* help) {
    command.add_option(name, value, help)
        ->check(CLI::Range(lo, hi))
        ->capture_default_str()
        ->group(group);
  };
  command
      .add_option("--world", args.world_name,
                  "realistic (effects the console does not model, drawn from the seed) or "
                  "nominal (the console's own parts: timing and identity checks)")
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--image-mode", args.image_mode,
                  "colour or grey: the cameras send single-channel images, as a rectified "
                  "mono pipeline does (either world)")
      ->capture_default_str()
      ->group(group);
  command
      .add_flag("--no-slave-dynamics", args.no_slave_dynamics,
                "the slave's joints are the servo step's setpoint, no PID on a plant")
      ->group(group);
  command
      .add_flag("--no-kinematic-errors", args.no_kinematic_errors,
                "the robot's DH and wrist are the console's nominal ones")
      ->group(group);
  command
      .add_flag("--no-lens-errors", args.no_lens_errors, "the endoscope is exactly its calibration")
      ->group(group);
  command
      .add_option("--background", args.background,
                  "what lies behind the board: tissue, bench (a plain white or grey lab bench) "
                  "or per-seed (drawn, half of the seeds each)")
      ->capture_default_str()
      ->group(group);
  command
      .add_flag("--no-look", args.no_look,
                "the nominal world's look: no drawn light, materials or background, no smoke, "
                "exposure control or JPEG")
      ->group(group);
  command.add_flag("--no-haze", args.no_haze, "no smoke in front of the scene")->group(group);
  command.add_flag("--no-jpeg", args.no_jpeg, "the camera sends its images uncompressed")
      ->group(group);
  command
      .add_flag("--no-auto-exposure", args.no_auto_exposure,
                "the camera's gain stays at 1 whatever the scene's brightness")
      ->group(group);
  command
      .add_option("--instruments", args.instruments,
                  "how the world draws the tools: console (the console's own parametric "
                  "model) or dvrk (dVRK's meshes, which the console does not have)")
      ->capture_default_str()
      ->group(group);
  command
      .add_flag("--no-motion-blur", args.no_motion_blur,
                "the sensor's exposure is instantaneous: moving tools are not smeared")
      ->group(group);
  option("--joint-offset-max-deg", args.joint_offset_max_deg, 0.0, 11.0,
         "each joint's zero off by up to this");
  option("--link-error-max-mm", args.link_error_max_mm, 0.0, 10.0,
         "each length of the chain off by up to this");
  option("--insertion-scale-max-pct", args.insertion_scale_max_pct, 0.0, 10.0,
         "the insertion's scale off by up to this");
  option("--wrist-coupling-max", args.wrist_coupling_max, 0.0, 0.2,
         "the wrist joints' cross-coupling, each term up to this");
  option("--wrist-backlash-deg", args.wrist_backlash_deg, 0.0, 11.0,
         "the wrist's play in pitch and yaw");
  option("--dynamics-spread", args.dynamics_spread, 0.0, 0.9,
         "each arm's inertias, friction and encoder noise scaled by 1 +- up to this");
  option("--focal-error-pct", args.focal_error_pct, 0.0, 20.0,
         "the true focal lengths off the calibration's by up to this");
  option("--k1-error", args.k1_error, 0.0, 0.5, "the true k1 off the calibration's by up to this");
  option("--baseline-error-mm", args.baseline_error_mm, 0.0, 2.0,
         "the true baseline off the calibration's by up to this");
}

}  // namespace

void addWorldOptions(CLI::App& command, WorldArgs& args) {
  command
      .add_option("--scenario", args.scenario,
                  "peg-transfer, davinci-replay (the recorded da Vinci motion); sim record also "
                  "handeye-calibration (a checkerboard capture set, docs/calibration.md)")
      ->capture_default_str();
  command
      .add_option("--duration", args.duration_s,
                  "simulated seconds (davinci-replay: at most the recording's 12.4)")
      ->capture_default_str();
  addSeedOption(command, args.seed, "seed of the run");
  command
      .add_option("--handeye-error-mm", args.handeye_error_mm,
                  "calibrated vs true hand-eye translation")
      ->capture_default_str();
  command
      .add_option("--handeye-error-deg", args.handeye_error_deg,
                  "calibrated vs true hand-eye rotation")
      ->capture_default_str();
  command
      .add_option("--wrist-offset-deg", args.wrist_offset_deg,
                  "true vs measured wrist joints, at most this much each")
      ->capture_default_str();
  command.add_option("--image-size", args.image_size,
                     "the endoscope's images, e.g. 1920x1080 for an HD rig: the calibration's "
                     "lenses on a resampled sensor (default: the calibration's size)");
  command.add_option("--calibration", args.calibration,
                     "OpenCV stereo calibration of the endoscope, T in mm (default: the recorded "
                     "da Vinci rig)");
  addHandEyeOption(command, args.handeye_files);
  command.add_flag("--tissue-fold", args.tissue_fold,
                   "a fold of tissue over the right-hand pegs, which the tools go under at times "
                   "(peg-transfer; docs/tissue.md)");
  command
      .add_option("--ecm", args.ecm,
                  "the endoscope: fixed, or on an ECM that the scripted camera control moves a "
                  "few times per run (peg-transfer; docs/moving-camera.md)")
      ->check(CLI::IsMember({"fixed", "scripted"}))
      ->capture_default_str();
  addRealisticWorldOptions(command, args);
}

}  // namespace sarpd::apps

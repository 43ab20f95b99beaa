// The world options shared by `sarpd demo` and `sarpd sim record` (world_args.hpp).

#include "world_args.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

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

void addWorldOptions(CLI::App& command, WorldArgs& args) {
  command.add_option(
      "--scenario", args.scenario,
      "peg-transfer (default), davinci-replay (the recorded da Vinci motion); sim record "
      "also handeye-calibration (a checkerboard capture set, docs/calibration.md)");
  command.add_option(
      "--duration", args.duration_s,
      "simulated seconds (default 30; davinci-replay: at most the recording's 12.4)");
  command.add_option("--seed", args.seed, "seed of the run (default 1)");
  command.add_option("--handeye-error-mm", args.handeye_error_mm,
                     "calibrated vs true hand-eye translation (default 8)");
  command.add_option("--handeye-error-deg", args.handeye_error_deg,
                     "calibrated vs true hand-eye rotation (default 4)");
  command.add_option("--wrist-offset-deg", args.wrist_offset_deg,
                     "true vs measured wrist joints, at most this much each (default 0.5)");
  command.add_option("--image-size", args.image_size,
                     "the endoscope's images, e.g. 1920x1080 for an HD rig: the calibration's "
                     "lenses on a resampled sensor (default: the calibration's size)");
  command.add_option("--calibration", args.calibration,
                     "OpenCV stereo calibration of the endoscope, T in mm (default: the recorded "
                     "da Vinci rig)");
  addHandEyeOption(command, args.handeye_files);
}

}  // namespace sarpd::apps

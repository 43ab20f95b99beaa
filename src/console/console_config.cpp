#include <cmath>
#include <set>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/console_config.hpp>
#include <sarpd/kinematics/builtin.hpp>

namespace sarpd::console {

namespace {

constexpr const char* kOptions = "ConsoleOptions";

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0)
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
}

}  // namespace

kinematics::Psm ConsoleArm::psm() const {
  return {kinematics::builtinArm(arm_model), kinematics::builtinTool(tool_model)};
}

void ConsoleOptions::validate() const {
  if (!std::isfinite(delay_s) || delay_s < 0.0)
    throw Error::inOptions(kOptions, "delay_s",
                           fmt::format("must be finite and >= 0, got {}", delay_s));
  if (!std::isfinite(tracking_rate_hz) || tracking_rate_hz < 0.0)
    throw Error::inOptions(
        kOptions, "tracking_rate_hz",
        fmt::format("must be finite and >= 0 (0: every frame), got {}", tracking_rate_hz));
  predictor.validate();
  opacity.validate();
  frame_check.validate();
  tissue.validate();
  camera.validate();
  requirePositive(stale_after_s, "stale_after_s");
  requirePositive(follow_tolerance_m, "follow_tolerance_m");
  requirePositive(alert_hold_s, "alert_hold_s");
}

tracking::HandEyeTrackerOptions ConsoleOptions::trackerOptions() const {
  tracking::HandEyeTrackerOptions t;
  t.images.eyes = tracking_eyes;
  t.acquisition.enabled = tracking_acquisition;
  t.window.enabled = tracking_window_solve;
  // On a worker on the wall clock, a search's time is frames the keypoints miss: at most a
  // quarter of the tracker's time (docs/tracking.md).
  if (asynchronous_tracking) t.acquisition.max_share = 0.25;
  return t;
}

void ConsoleConfig::validate() const {
  if (arms.empty()) throw Error("ConsoleConfig: no arms");
  std::set<std::string> names;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const ConsoleArm& arm = arms[a];
    const std::string where = fmt::format("ConsoleConfig.arms[{}]", a);
    if (arm.name.empty()) throw Error(where + ".name: empty");
    if (!names.insert(arm.name).second)
      throw Error(fmt::format("{}.name: '{}' is given twice", where, arm.name));
    (void)arm.psm();  // an unknown model is an error now, not at the first frame
    if (!arm.T_cam_base_calibrated.matrix().allFinite())
      throw Error(fmt::format("{} ({}).T_cam_base_calibrated: not finite", where, arm.name));
    arm.mapping.validate();
    if (arm.start &&
        (!arm.start->T_base_tip.matrix().allFinite() || !std::isfinite(arm.start->jaw)))
      throw Error(fmt::format("{} ({}).start: not finite", where, arm.name));
  }
  rig.validate();
  options.validate();
  if (ecm) ecm->validate();
}

std::vector<std::string> ConsoleConfig::armNames() const {
  std::vector<std::string> out;
  for (const ConsoleArm& arm : arms)
    out.push_back(arm.name);
  return out;
}

}  // namespace sarpd::console

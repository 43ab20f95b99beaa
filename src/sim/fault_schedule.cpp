#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/fault_schedule.hpp>

namespace sarpd::sim {

namespace {

void validateWindows(const std::vector<FaultWindow>& windows, const std::string& list) {
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const FaultWindow& w = windows[i];
    const std::string field = fmt::format("{}[{}]", list, i);
    if (!std::isfinite(w.start_s) || w.start_s < 0.0)
      throw Error::inOptions("FaultSchedule", field + ".start_s",
                             fmt::format("must be finite and >= 0, got {}", w.start_s));
    if (!std::isfinite(w.end_s) || w.end_s <= w.start_s)
      throw Error::inOptions(
          "FaultSchedule", field + ".end_s",
          fmt::format("must be finite and after start_s ({}), got {}", w.start_s, w.end_s));
    if (i > 0 && w.start_s < windows[i - 1].end_s)
      throw Error::inOptions("FaultSchedule", field + ".start_s",
                             fmt::format("must not be before {}[{}].end_s ({}), got {}", list,
                                         i - 1, windows[i - 1].end_s, w.start_s));
  }
}

void validateLink(const std::vector<teleop::LinkWindow>& windows, const std::string& list) {
  teleop::DelayChannelOptions link;
  link.windows = windows;
  try {
    link.validate();
  } catch (const Error& e) {
    throw Error::inOptions("FaultSchedule", list, e.what());
  }
}

bool inAny(const std::vector<FaultWindow>& windows, double t_s) {
  return std::any_of(windows.begin(), windows.end(),
                     [t_s](const FaultWindow& w) { return w.contains(t_s); });
}

cv::Mat blackLike(const cv::Mat& image) {
  return cv::Mat::zeros(image.size(), image.type());
}

}  // namespace

std::string_view toString(CameraFaultKind kind) {
  switch (kind) {
    case CameraFaultKind::kFrozen:
      return "frozen";
    case CameraFaultKind::kBlack:
      return "black";
    case CameraFaultKind::kDropped:
      return "dropped";
  }
  return "unknown";
}

double FaultSchedule::lastEnd() const {
  double end = 0.0;
  for (const auto& w : to_robot)
    end = std::max(end, w.end_s);
  for (const auto& w : to_console)
    end = std::max(end, w.end_s);
  for (const auto& f : camera)
    end = std::max(end, f.window.end_s);
  for (const auto& w : joint_nan)
    end = std::max(end, w.end_s);
  for (const auto& w : ecm_missing)
    end = std::max(end, w.end_s);
  for (const auto& w : master_nan)
    end = std::max(end, w.end_s);
  for (const auto& o : occlusions)
    end = std::max(end, o.start_s + o.duration_s);
  return end;
}

void FaultSchedule::validate() const {
  validateLink(to_robot, "to_robot");
  validateLink(to_console, "to_console");
  std::vector<FaultWindow> camera_windows;
  for (const CameraFault& f : camera)
    camera_windows.push_back(f.window);
  validateWindows(camera_windows, "camera");
  validateWindows(joint_nan, "joint_nan");
  validateWindows(ecm_missing, "ecm_missing");
  validateWindows(master_nan, "master_nan");
  for (std::size_t i = 0; i < occlusions.size(); ++i) {
    try {
      occlusions[i].validate();
    } catch (const Error& e) {
      throw Error::inOptions("FaultSchedule", fmt::format("occlusions[{}]", i), e.what());
    }
  }
}

std::vector<std::string> faultScheduleNames() {
  return {"none", "storm"};
}

FaultSchedule stormSchedule(const std::string& occluded_arm) {
  FaultSchedule s;
  s.name = "storm";
  // 2-5 s: a bad link both ways (the issue: jitter up to 200 ms, 10 % loss, reordering).
  const teleop::LinkWindow rough{.start_s = 2.0,
                                 .end_s = 5.0,
                                 .outage = false,
                                 .jitter_s = 0.2,
                                 .loss_probability = 0.1,
                                 .allow_reordering = true};
  s.to_robot.push_back(rough);
  s.to_console.push_back(rough);
  // A 3 s outage in each direction. Each fault reaches the console at least 1 s after the one
  // before has settled, so that each recovery is timed alone.
  s.to_robot.push_back({.start_s = 7.0, .end_s = 10.0, .outage = true});
  s.to_console.push_back({.start_s = 12.0, .end_s = 15.0, .outage = true});
  // The camera: black, frozen, then dropped frames. Frozen images are only a fault, and only
  // detectable, while the arms move (a still scene's images are rightly the same), so the frozen
  // window sits where the scripted surgeon of seed 1 moves an arm at d = 1 s (robot time
  // 18.6-19.0 s, the second arm at 27-75 mm/s; both pause at 16.1-17.6 s, docs/faults.md).
  s.camera.push_back({{17.0, 17.3}, CameraFaultKind::kBlack});
  s.camera.push_back({{18.6, 19.0}, CameraFaultKind::kFrozen});
  s.camera.push_back({{20.0, 20.5}, CameraFaultKind::kDropped});
  // A burst of NaN joint values from the robot's encoders, then from the master.
  s.joint_nan.push_back({21.5, 21.8});
  // With a moving endoscope, frames without the ECM's joints (nothing for a fixed camera).
  s.ecm_missing.push_back({22.5, 22.8});
  s.master_nan.push_back({23.5, 23.8});
  // One tool behind tissue.
  s.occlusions.push_back({.arm = occluded_arm, .start_s = 25.0, .duration_s = 2.0});
  return s;
}

FaultSchedule scheduleByName(std::string_view name) {
  if (name == "none") return {};
  if (name == "storm") return stormSchedule();
  throw Error(fmt::format("unknown fault schedule '{}' (known: {})", name,
                          fmt::join(faultScheduleNames(), ", ")));
}

std::vector<FaultEvent> faultEvents(const FaultSchedule& schedule, double half_delay_s) {
  std::vector<FaultEvent> events;
  const auto linkKind = [](const teleop::LinkWindow& w, const char* direction) {
    return fmt::format("{} {}", w.outage ? "outage" : "jitter/loss/reordering", direction);
  };
  for (const auto& w : schedule.to_robot)
    events.push_back({linkKind(w, "to robot"), w.start_s, w.end_s, w.end_s});
  for (const auto& w : schedule.to_console)
    events.push_back({linkKind(w, "to console"), w.start_s, w.end_s, w.end_s + half_delay_s});
  for (const auto& f : schedule.camera)
    events.push_back({fmt::format("{} frames", toString(f.kind)), f.window.start_s, f.window.end_s,
                      f.window.end_s + half_delay_s});
  for (const auto& w : schedule.joint_nan)
    events.push_back({"NaN joints from robot", w.start_s, w.end_s, w.end_s + half_delay_s});
  for (const auto& w : schedule.master_nan)
    events.push_back({"NaN commands from master", w.start_s, w.end_s, w.end_s});
  for (const auto& o : schedule.occlusions)
    events.push_back({fmt::format("{} occluded", o.arm), o.start_s, o.start_s + o.duration_s,
                      o.start_s + o.duration_s + half_delay_s});
  std::stable_sort(events.begin(), events.end(), [](const FaultEvent& a, const FaultEvent& b) {
    return a.settles_at_s < b.settles_at_s;
  });
  return events;
}

RobotFaults::RobotFaults(FaultSchedule schedule) : schedule_(std::move(schedule)) {}

std::optional<RobotFrame> RobotFaults::apply(RobotFrame frame) {
  const double t_s = teleop::nsToSeconds(frame.stamp);
  const auto camera = std::find_if(schedule_.camera.begin(), schedule_.camera.end(),
                                   [t_s](const CameraFault& f) { return f.window.contains(t_s); });
  if (camera == schedule_.camera.end()) {
    last_left_ = frame.left;
    last_right_ = frame.right;
  } else {
    switch (camera->kind) {
      case CameraFaultKind::kDropped:
        return std::nullopt;
      case CameraFaultKind::kBlack:
        frame.left = blackLike(frame.left);
        frame.right = blackLike(frame.right);
        break;
      case CameraFaultKind::kFrozen:
        // Before any good frame there is nothing to repeat: the camera sends black.
        frame.left = last_left_.empty() ? blackLike(frame.left) : last_left_;
        frame.right = last_right_.empty() ? blackLike(frame.right) : last_right_;
        break;
    }
  }
  if (inAny(schedule_.joint_nan, t_s)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto& q : frame.q)
      q.fill(nan);
    std::fill(frame.jaw.begin(), frame.jaw.end(), nan);
    if (frame.q_ecm) frame.q_ecm->fill(nan);
  }
  if (inAny(schedule_.ecm_missing, t_s)) {
    frame.q_ecm.reset();
    frame.q_ecm_setpoint.reset();
  }
  return frame;
}

FaultyCommands::FaultyCommands(std::unique_ptr<CommandSource> inner,
                               std::vector<FaultWindow> nan_windows)
    : inner_(std::move(inner)), nan_windows_(std::move(nan_windows)) {
  if (!inner_) throw Error("FaultyCommands: no command source");
}

ConsoleCommand FaultyCommands::at(TimeNs t) {
  ConsoleCommand command = inner_->at(t);
  if (inAny(nan_windows_, teleop::nsToSeconds(t))) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto& sample : command.master) {
      sample.T_display_master.matrix().setConstant(nan);
      sample.gripper = nan;
    }
    for (auto& target : command.targets) {
      target.T_base_tip.matrix().setConstant(nan);
      target.jaw = nan;
    }
  }
  return command;
}

std::size_t nonFiniteValues(const std::vector<teleop::SlaveTarget>& targets) {
  std::size_t count = 0;
  for (const auto& target : targets) {
    const auto& m = target.T_base_tip.matrix();
    for (Eigen::Index i = 0; i < m.size(); ++i)
      count += std::isfinite(m.data()[i]) ? 0 : 1;
    count += std::isfinite(target.jaw) ? 0 : 1;
  }
  return count;
}

}  // namespace sarpd::sim

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/ros/ar_console.hpp>
#include <sarpd/sim/tool_overlay.hpp>

namespace sarpd::ros1 {

namespace {

ArConsoleOptions validated(ArConsoleOptions options) {
  options.validate();
  return options;
}

}  // namespace

void ArConsoleOptions::validate() const {
  if (!std::isfinite(delay_s) || delay_s < 0.0)
    throw Error::inOptions("ArConsoleOptions", "delay_s",
                           fmt::format("must be finite and >= 0, got {}", delay_s));
  if (!std::isfinite(tracking_rate_hz) || tracking_rate_hz < 0.0)
    throw Error::inOptions(
        "ArConsoleOptions", "tracking_rate_hz",
        fmt::format("must be finite and >= 0 (0: every frame), got {}", tracking_rate_hz));
}

tracking::HandEyeTrackerOptions realTimeTrackerOptions(const ArConsoleOptions& o) {
  tracking::HandEyeTrackerOptions t;
  t.eyes = o.tracking_eyes;
  t.acquisition = o.tracking_acquisition;
  t.window_solve = o.tracking_window_solve;
  // On the wall clock a search's time is frames the keypoints miss: at most a quarter of the
  // tracker's, as in the real-time pipeline.
  t.acquisition_max_share = 0.25;
  return t;
}

ArConsole::ArConsole(const sim::WorldSetup& world,
                     std::vector<teleop::TeleopMappingOptions> mappings, ArConsoleOptions options)
    : world_(world), options_(validated(options)), display_(world.rig) {
  if (world_.arms.empty()) throw Error("ArConsole: no arms");
  if (mappings.size() != world_.arms.size())
    throw Error(
        fmt::format("ArConsole: {} mappings for {} arms", mappings.size(), world_.arms.size()));
  const std::vector<kinematics::Psm> psms = world_.psms();
  for (std::size_t a = 0; a < world_.arms.size(); ++a) {
    const sim::ArmSetup& setup = world_.arms[a];
    mappings[a].validate();
    arms_.push_back(
        Arm{setup.name, psms[a], setup.T_cam_base_calibrated, mappings[a], std::nullopt,
            teleop::Predictor(psms[a], teleop::PredictorOptions{}, setup.q0, setup.jaw0),
            std::nullopt, ""});
    display_.addTool(render::buildToolMeshes(psms[a].tool().geometry));
  }
  if (options_.tracking) {
    tracker_ = std::make_unique<sim::TrackerRunner>(
        tracking::HandEyeTracker(world_.rig, sim::trackerTools(world_, psms),
                                 realTimeTrackerOptions(options_)),
        sim::TrackerRunner::Mode::kAsynchronous);
  }
}

ArConsole::~ArConsole() = default;

const std::string& ArConsole::armName(std::size_t arm) const {
  return arms_.at(arm).name;
}

void ArConsole::measured(std::size_t arm, const kinematics::PsmJoints& q, double jaw) {
  const std::lock_guard lock(mutex_);
  Arm& a = arms_.at(arm);
  if (a.mapping) return;
  teleop::SlaveTarget initial;
  initial.T_base_tip = a.psm.tipPose(q);
  initial.jaw = jaw;
  a.mapping.emplace(a.mapping_options, initial);
  a.predictor.reset(q, jaw);
}

std::optional<teleop::SlaveTarget> ArConsole::master(std::size_t arm,
                                                     const teleop::MasterSample& sample,
                                                     std::optional<teleop::MappingStatus>* status) {
  const std::lock_guard lock(mutex_);
  Arm& a = arms_.at(arm);
  if (status) status->reset();
  if (!a.mapping) return std::nullopt;
  const teleop::MappingStatus s = a.mapping->update(sample);
  if (status) *status = s;
  if (teleop::isRejected(s)) return std::nullopt;
  teleop::SlaveTarget target = a.mapping->target();
  target.stamp = sample.stamp;
  a.predictor.update(target);
  return target;
}

void ArConsole::resync() {
  const std::lock_guard lock(mutex_);
  for (Arm& a : arms_)
    a.mapping.reset();
}

void ArConsole::setHandEye(std::size_t arm, const Pose& T_cam_base, const std::string& source) {
  const std::lock_guard lock(mutex_);
  Arm& a = arms_.at(arm);
  a.T_cam_base_external = T_cam_base;
  a.external_source = source;
}

bool ArConsole::started(std::size_t arm) const {
  const std::lock_guard lock(mutex_);
  return arms_.at(arm).mapping.has_value();
}

ArConsole::Shown ArConsole::display(const AssembledFrame& frame, double fps,
                                    const std::string& status_line) {
  return draw(frame, fps, status_line, true);
}

ArConsole::Shown ArConsole::draw(const AssembledFrame& frame, double fps,
                                 const std::string& status_line, bool track) {
  if (frame.q.size() != arms_.size() || frame.jaw.size() != arms_.size())
    throw Error(fmt::format("ArConsole: a frame with joints for {} arms, expected {}",
                            frame.q.size(), arms_.size()));
  for (std::size_t a = 0; a < arms_.size(); ++a)
    measured(a, frame.q[a], frame.jaw[a]);
  Shown shown;
  if (tracker_) {
    // A frame's stamp, not the wall clock: the rate of the robot's time, whatever the link does.
    const bool due = !last_tracked_stamp_ || options_.tracking_rate_hz == 0.0 ||
                     frame.stamp < *last_tracked_stamp_ ||
                     frame.stamp - *last_tracked_stamp_ >=
                         teleop::secondsToNs(1.0 / options_.tracking_rate_hz) - 1'000'000;
    if (track && due) {
      last_tracked_stamp_ = frame.stamp;
      sim::TrackerFrame job{frame.stamp, frame.left, frame.right, {}};
      for (std::size_t a = 0; a < arms_.size(); ++a)
        job.tools.push_back({arms_[a].psm.fk(frame.q[a], frame.jaw[a])});
      tracker_->submit(std::move(job));
    }
    shown.tracked = tracker_->latest();
  }
  std::vector<teleop::Prediction> predictions;
  std::vector<bool> started;
  std::vector<std::optional<Pose>> external;
  std::vector<std::string> external_source;
  {
    const std::lock_guard lock(mutex_);
    for (const Arm& a : arms_) {
      predictions.push_back(a.predictor.current());
      started.push_back(a.mapping.has_value());
      external.push_back(a.T_cam_base_external);
      external_source.push_back(a.external_source);
    }
  }
  std::vector<render::ToolFrameInput> inputs(arms_.size());
  render::HudInfo hud{.delay_s = options_.delay_s, .fps = fps, .tools = {}};
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    const Arm& arm = arms_[a];
    const sim::OverlayHandEye handeye =
        sim::overlayHandEye(arm.T_cam_base_calibrated, shown.tracked ? &*shown.tracked : nullptr, a,
                            external[a], external_source[a]);
    const bool visible = options_.prediction && started[a];
    shown.T_cam_base.push_back(handeye.T_cam_base);
    inputs[a] = sim::toolOverlay(arm.psm, predictions[a], arm.psm.tipPose(frame.q[a]),
                                 handeye.T_cam_base, a, visible)
                    .input;
    hud.tools.push_back({.name = arm.name,
                         .tracking = started[a] ? handeye.source : "waiting for its joints",
                         .alpha = visible ? inputs[a].alpha : 0.0F});
  }
  std::vector<render::HudLine> lines = render::hudLines(hud);
  if (!status_line.empty()) lines.push_back({status_line});
  display_.setImages(frame.left, frame.right);
  display_.setHud(render::renderHud(lines));
  (void)display_.render(inputs);
  shown.left = display_.readEye(render::Eye::kLeft);
  shown.right = display_.readEye(render::Eye::kRight);
  last_frame_ = frame;
  return shown;
}

std::optional<ArConsole::Shown> ArConsole::redisplay(double fps, const std::string& status_line) {
  if (!last_frame_) return std::nullopt;
  const AssembledFrame frame = *last_frame_;  // draw() replaces last_frame_
  return draw(frame, fps, status_line, false);
}

}  // namespace sarpd::ros1

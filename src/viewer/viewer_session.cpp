#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/viewer/viewer_session.hpp>

namespace sarpd::viewer {

namespace {

/// A master sample more than this late is not worth catching up on (the window was dragged, the
/// machine stalled): the console skips to now instead of sending a burst of old samples.
constexpr TimeNs kMaxCatchUpNs = 200'000'000;

sim::Scenario pegTransfer(const ViewerOptions& o) {
  o.validate();
  sim::ScenarioOptions so;
  so.name = "peg-transfer";
  so.seed = o.seed;
  so.handeye_error_mm = o.handeye_error_mm;
  so.handeye_error_deg = o.handeye_error_deg;
  so.image_width = o.image_width;
  so.image_height = o.image_height;
  so.calibration = o.calibration;
  return sim::makeScenario(so);
}

std::vector<geometry::Pose> masterHomes(const sim::PegTransferSetup& setup) {
  std::vector<geometry::Pose> homes;
  for (const sim::PegTransferArm& arm : setup.arms)
    homes.push_back(arm.T_display_master_home);
  return homes;
}

}  // namespace

void ViewerOptions::validate() const {
  if (!std::isfinite(delay_s) || delay_s < 0.0 || delay_s > 10.0)
    throw Error::inOptions("ViewerOptions", "delay_s",
                           fmt::format("must be in [0, 10] s, got {}", delay_s));
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz <= 0.0 || frame_rate_hz > 240.0)
    throw Error::inOptions("ViewerOptions", "frame_rate_hz",
                           fmt::format("must be in (0, 240] Hz, got {}", frame_rate_hz));
  if (!std::isfinite(control_rate_hz) || control_rate_hz <= 0.0 || control_rate_hz > 2000.0)
    throw Error::inOptions("ViewerOptions", "control_rate_hz",
                           fmt::format("must be in (0, 2000] Hz, got {}", control_rate_hz));
  opacity.validate();
  master.validate();
  task.validate();
}

ViewerSession::ViewerSession(const ViewerOptions& options)
    : ViewerSession(options, pegTransfer(options)) {}

ViewerSession::ViewerSession(const ViewerOptions& options, sim::Scenario scenario)
    : options_(options),
      world_(scenario.world),
      delay_s_(options.delay_s),
      master_(options.master, masterHomes(scenario.peg_transfer->setup())),
      recorder_(options.trials_csv) {
  console::ConsoleConfig config;
  config.arms = scenario.consoleArms();
  config.rig = world_.rig_calibrated;
  config.options.delay_s = delay_s_;
  config.options.prediction = options.prediction;
  config.options.tracking = true;  // setTracking() turns it off and on from the panel
  config.options.tracking_eyes = tracking::TrackingEyes::kStereo;
  config.options.asynchronous_tracking = true;
  config.options.opacity = options.opacity;
  console_ = std::make_unique<console::Console>(std::move(config));
  console_->setTracking(options.tracking);
  sim::SimulatedRobotOptions robot;
  robot.frame_rate_hz = options.frame_rate_hz;
  robot.seed = options.seed;
  robot.silhouettes = false;  // nothing scores the predictions live
  robot.interactive_task = true;
  robot.task = options.task;
  robot_ =
      std::make_unique<sim::SimulatedRobot>(world_, std::vector<sim::PegTransferEvent>{}, robot);
}

ViewerSession::~ViewerSession() = default;

const sim::PegTransferTask& ViewerSession::task() const {
  return *robot_->task();
}

void ViewerSession::setDelay(double delay_s) {
  ViewerOptions changed = options_;
  changed.delay_s = delay_s;
  changed.validate();
  console_->setDelay(delay_s);
  options_.delay_s = delay_s_ = delay_s;
}

void ViewerSession::setPrediction(bool on) {
  options_.prediction = on;
  console_->setPrediction(on);
}

void ViewerSession::setTracking(bool on) {
  options_.tracking = on;
  console_->setTracking(on);
}

void ViewerSession::setOpacity(const teleop::OpacityOptions& opacity) {
  console_->setOpacity(opacity);
  options_.opacity = opacity;
}

void ViewerSession::resetTask() {
  robot_->resetTask();
}

ViewerStep ViewerSession::step(TimeNs t, const DeviceInput& input) {
  if (started_ && t < last_t_)
    throw Error(fmt::format("ViewerSession::step: time went back from {} to {} ns", last_t_, t));
  master_.update(input, started_ ? teleop::nsToSeconds(t - last_t_) : 0.0);
  started_ = true;
  last_t_ = t;
  const TimeNs half_delay = teleop::secondsToNs(0.5 * delay_s_);

  // Console: the masters at each control tick up to t, through the mapping and the predictor.
  const TimeNs period = teleop::secondsToNs(1.0 / options_.control_rate_hz);
  if (t - next_control_ > kMaxCatchUpNs) next_control_ = t - t % period;
  while (next_control_ <= t) {
    sim::ConsoleCommand command;
    command.stamp = next_control_;
    for (std::size_t a = 0; a < master_.armCount(); ++a)
      command.master.push_back(master_.sample(a, next_control_));
    sim::sendThrough(*console_, command);
    to_robot_.push(std::move(command.targets), next_control_);
    next_control_ += period;
  }

  // Robot: the targets that have crossed the link, its servo to t, a frame when one is due.
  for (const auto& targets : to_robot_.pop(t, half_delay))
    robot_->command(targets, t);
  robot_->advance(t);
  const std::optional<TimeNs> due = robot_->nextFrameTime();
  if (due && *due <= t) to_console_.push(robot_->capture(t), t);

  ViewerStep out;
  for (const sim::TaskEvent& e : robot_->takeTaskEvents()) {
    recorder_.count(e.kind, t);
    out.events.push_back(e);
  }
  if (recorder_.recording() && robot_->task()->complete()) out.trial_finished = recorder_.stop(t);

  // Console: the frames back, checked; the newest good one is drawn (older ones are not worth
  // it).
  std::optional<std::uint64_t> newest;
  for (const sim::RobotFrame& frame : to_console_.pop(t, half_delay)) {
    if (console_->receive(frame, t) == console::FrameRejection::kNone) newest = frame.index;
  }
  if (newest) {
    const console::DisplayRecord& shown = console_->display(t);
    out.displayed = true;
    out.frame = *newest;
    for (std::size_t a = 0; a < shown.tools.size(); ++a) {
      out.p_tip_base_shown.push_back(shown.tools[a].T_base_tip_shown.translation());
      out.p_tip_base_predicted.push_back(console_->prediction(a).T_base_tip.translation());
    }
  }
  (void)console_->takeEvents();
  return out;
}

}  // namespace sarpd::viewer

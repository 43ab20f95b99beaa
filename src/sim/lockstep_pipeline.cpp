#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <sarpd/console/console.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/demo_video.hpp>
#include <sarpd/sim/display_pacer.hpp>
#include <sarpd/sim/fault_schedule.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/run_scorer.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>

#include "pipeline_drivers.hpp"

namespace sarpd::sim {

PipelineResult runLockstep(const PipelineOptions& options, const FrameSink& sink) {
  return runLockstep(makePipelineParts(options), options, sink);
}

PipelineResult runLockstep(const PipelineParts& parts, const PipelineOptions& options,
                           const FrameSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();

  // One thread, one GL context for the robot's camera, the console's display and the scorer.
  render::GlContext context(
      {.width = 2 * parts.world.rig.left.width, .height = parts.world.rig.left.height});
  const std::unique_ptr<RobotSide> robot = parts.make_robot();
  const std::unique_ptr<CommandSource> commands = parts.make_commands();
  sarpd::console::Console console(consoleConfig(parts, options, false));
  RunScorer scorer(parts.world, options.delay_s);
  DemoVideo video(teleop::secondsToNs(0.5 * options.delay_s), parts.end, sink);

  // The link, one channel per direction (eq. 3), with the schedule's windows; the ground truth
  // the metrics score with travels beside it on a faultless channel (a lost or faulted frame must
  // not change what the predictions are compared with).
  teleop::DelayChannel<std::vector<teleop::SlaveTarget>> to_robot(
      linkOptions(parts, options, LinkDirection::kToRobot));
  // The camera control's commands (a moving endoscope) travel the same link.
  teleop::DelayChannel<kinematics::EcmJoints> camera_to_robot(
      linkOptions(parts, options, LinkDirection::kToRobot));
  teleop::DelayChannel<RobotFrame> to_console(
      linkOptions(parts, options, LinkDirection::kToConsole));
  teleop::DelayChannel<RobotFrame> truth_to_console(
      linkOptions(parts, options, LinkDirection::kTruth));
  RobotFaults robot_faults(parts.faults);
  DisplayPacer pacer(teleop::secondsToNs(1.0 / parts.frame_rate_hz));
  std::size_t nan_in_commands = 0;

  const TimeNs control_period = teleop::secondsToNs(1.0 / parts.control_rate_hz);
  const TimeNs never = std::numeric_limits<TimeNs>::max();
  std::uint64_t master_index = 0;
  teleop::SimulatedClock clock;

  while (true) {
    // The next event: a master sample, a camera frame, a delivery on either link or a display
    // that is due without a new frame.
    const TimeNs next_master = static_cast<TimeNs>(master_index) * control_period;
    const TimeNs next_frame = robot->nextFrameTime().value_or(never);
    TimeNs t = std::min(next_master, next_frame);
    if (const auto d = to_robot.nextDeliveryTime()) t = std::min(t, *d);
    if (const auto d = camera_to_robot.nextDeliveryTime()) t = std::min(t, *d);
    if (const auto d = to_console.nextDeliveryTime()) t = std::min(t, *d);
    if (const auto d = truth_to_console.nextDeliveryTime()) t = std::min(t, *d);
    if (console.hasFrame()) {
      if (const auto d = pacer.due(console.hasNewFrame())) t = std::min(t, *d);
    }
    if (t > parts.end) break;
    clock.set(t);

    // 1. Console: the master sample through the mapping and the predictor, sent to the robot.
    if (t == next_master) {
      ConsoleCommand command = commands->at(t);
      sendThrough(console, command);
      nan_in_commands += nonFiniteValues(command.targets);
      (void)to_robot.send(std::move(command.targets), t, clock);
      if (command.camera) {
        if (const std::optional<kinematics::EcmJoints> sent = console.camera(*command.camera, t))
          (void)camera_to_robot.send(*sent, t, clock);
      }
      ++master_index;
    }
    // 2. Robot: commands that arrive now, then its dynamics up to now.
    for (const auto& envelope : to_robot.receive(clock))
      robot->command(envelope.payload, t);
    for (const auto& envelope : camera_to_robot.receive(clock))
      robot->commandCamera(envelope.payload, t);
    robot->advance(t);
    // 3. Robot: the camera frame of this instant, with the joints measured with it; the camera's
    // and the encoders' faults happen here.
    if (t == next_frame) {
      RobotFrame frame = robot->capture(t);
      (void)truth_to_console.send(frame, t, clock);
      if (std::optional<RobotFrame> sent = robot_faults.apply(std::move(frame)))
        (void)to_console.send(std::move(*sent), t, clock);
    }
    // 4. Console: the truth of the frames taken d/2 ago scores earlier predictions; the frames
    // that arrive are checked, and the newest good one is displayed with the current prediction
    // over it when the display is due (display_pacer.hpp); with none, the last one again.
    for (const auto& envelope : truth_to_console.receive(clock)) {
      scorer.score(envelope.payload);
      video.taken(envelope.payload.stamp, envelope.payload.left, envelope.payload.right);
    }
    for (const auto& envelope : to_console.receive(clock)) {
      if (console.receive(envelope.payload, t) == sarpd::console::FrameRejection::kNone)
        scorer.accepted(envelope.payload.truth);
    }
    const bool fresh = console.hasNewFrame();
    if (console.hasFrame() && pacer.displayNow(t, fresh)) {
      (void)scorer.displayed(console.display(t));
      pacer.displayed(t, fresh);
      if (sink) {
        const sarpd::console::DelayedFrame& shown = console.shownFrame();
        video.displayed(t, console.readSideBySide(), shown.left, shown.right);
      }
    }
    (void)console.takeEvents();  // what a log would say; the metrics have it all
  }
  // Frames the robot took before the end but the console never displayed still tell what the
  // predictions shown before the end turned into.
  for (const auto& envelope : truth_to_console.receive(never)) {
    scorer.score(envelope.payload);
    video.taken(envelope.payload.stamp, envelope.payload.left, envelope.payload.right);
  }
  video.finish();

  PipelineResult result;
  MetricsAccumulator accumulator(MetricsOptions{.warmup_s = options.warmup_s});
  result.frames = scorer.takeFrames();
  for (const FrameMetrics& fm : result.frames)
    accumulator.add(fm);
  result.summary = accumulator.summary();
  result.run = parts.run;
  result.run.world = scorer.world(parts.run.seed);
  result.run.predictor_fit = scorer.predictorFit();
  result.run.tissue_depth_displays = scorer.tissueDepthDisplays();
  result.run.frame_camera_displays = scorer.frameCameraDisplays();
  result.run.view_displays = scorer.viewDisplays();
  result.run.camera_predictor_fit = scorer.cameraPredictorFit();
  result.timing.mode = "lockstep";
  result.timing.simulated_s = teleop::nsToSeconds(parts.end);
  result.timing.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.faults = faultResult(parts, options, result.frames, console.rejections(), nan_in_commands,
                              to_robot.stats(), to_console.stats());
  return result;
}

}  // namespace sarpd::sim

#include <algorithm>
#include <chrono>
#include <limits>
#include <utility>
#include <vector>

#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/console_side.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

PipelineResult runLockstep(const PipelineOptions& options, const FrameSink& sink) {
  return runLockstep(makePipelineParts(options), options, sink);
}

PipelineResult runLockstep(const PipelineParts& parts, const PipelineOptions& options,
                           const FrameSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();

  // One thread, one GL context for the robot's camera and the console's display.
  render::GlContext context(
      {.width = 2 * parts.world.rig.left.width, .height = parts.world.rig.left.height});
  const std::unique_ptr<RobotSide> robot = parts.make_robot();
  ConsoleSide console(parts.world, parts.make_commands(),
                      {.delay_s = options.delay_s,
                       .prediction = options.prediction,
                       .tracking = options.tracking,
                       .tracking_eyes = options.tracking_eyes,
                       .tracking_acquisition = options.tracking_acquisition,
                       .tracking_window_solve = options.tracking_window_solve,
                       .asynchronous_tracking = false,
                       .opacity = {},
                       .score_predictions = true,
                       .compose_video = true});

  // The link, one channel per direction (eq. 3).
  teleop::DelayChannelOptions link;
  link.delay_s = 0.5 * options.delay_s;
  link.seed = parts.run.seed;
  teleop::DelayChannel<std::vector<teleop::SlaveTarget>> to_robot(link);
  teleop::DelayChannel<RobotFrame> to_console(link);

  const TimeNs control_period = teleop::secondsToNs(1.0 / parts.control_rate_hz);
  const TimeNs never = std::numeric_limits<TimeNs>::max();
  std::uint64_t master_index = 0;
  teleop::SimulatedClock clock;

  while (true) {
    // The next event: a master sample, a camera frame or a delivery on either link.
    const TimeNs next_master = static_cast<TimeNs>(master_index) * control_period;
    const TimeNs next_frame = robot->nextFrameTime().value_or(never);
    TimeNs t = std::min(next_master, next_frame);
    if (const auto d = to_robot.nextDeliveryTime()) t = std::min(t, *d);
    if (const auto d = to_console.nextDeliveryTime()) t = std::min(t, *d);
    if (t > parts.end) break;
    clock.set(t);

    // 1. Console: the master sample through the mapping and the predictor, sent to the robot.
    if (t == next_master) {
      to_robot.send(console.sample(t).targets, t, clock);
      ++master_index;
    }
    // 2. Robot: commands that arrive now, then its dynamics up to now.
    for (const auto& envelope : to_robot.receive(clock))
      robot->command(envelope.payload, t);
    robot->advance(t);
    // 3. Robot: the camera frame of this instant, with the joints measured with it.
    if (t == next_frame) {
      RobotFrame frame = robot->capture(t);
      to_console.send(std::move(frame), t, clock);
    }
    // 4. Console: delayed frames arrive: their truth scores earlier predictions, then they are
    // displayed with the current prediction over them.
    for (auto& envelope : to_console.receive(clock)) {
      console.score(envelope.payload);
      const ConsoleSide::Displayed shown = console.display(envelope.payload, t);
      if (sink)
        sink(shown.video, std::min(1.0, teleop::nsToSeconds(t) / teleop::nsToSeconds(parts.end)));
    }
  }
  // Frames the robot took before the end but the console never displayed still tell what the
  // predictions shown before the end turned into.
  for (const auto& envelope : to_console.receive(never))
    console.score(envelope.payload);

  PipelineResult result;
  MetricsAccumulator accumulator(MetricsOptions{.warmup_s = options.warmup_s});
  result.frames = console.takeFrames();
  for (const FrameMetrics& fm : result.frames)
    accumulator.add(fm);
  result.summary = accumulator.summary();
  result.run = parts.run;
  result.timing.mode = "lockstep";
  result.timing.simulated_s = teleop::nsToSeconds(parts.end);
  result.timing.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sarpd::sim

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <latch>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include <sarpd/console/console.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/demo_video.hpp>
#include <sarpd/sim/display_pacer.hpp>
#include <sarpd/sim/fault_schedule.hpp>
#include <sarpd/sim/realtime_pipeline.hpp>
#include <sarpd/sim/run_scorer.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>

#include "pipeline_drivers.hpp"

namespace sarpd::sim {

namespace {

constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();
/// The longest a side sleeps before it looks again (a new message may have been sent meanwhile).
constexpr TimeNs kPollNs = 2'000'000;

/// What the two threads share: the link, the clock, the first error and the stop flag.
struct Shared {
  Shared(const PipelineParts& parts, const PipelineOptions& options)
      : to_robot(linkOptions(parts, options, LinkDirection::kToRobot)),
        camera_to_robot(linkOptions(parts, options, LinkDirection::kToRobot)),
        to_console(linkOptions(parts, options, LinkDirection::kToConsole)),
        truth_to_console(linkOptions(parts, options, LinkDirection::kTruth)) {}

  teleop::DelayChannel<std::vector<teleop::SlaveTarget>> to_robot;
  teleop::DelayChannel<kinematics::EcmJoints> camera_to_robot;  ///< the camera control's
  teleop::DelayChannel<RobotFrame> to_console;
  /// The frames' ground truth for the metrics, never faulted (lockstep_pipeline.cpp).
  teleop::DelayChannel<RobotFrame> truth_to_console;
  std::latch ready{2};  ///< both sides built (GL contexts, meshes): the clock may start
  std::latch go{1};
  std::optional<teleop::WallClock> clock;  ///< set before `go` opens, read-only afterwards
  std::atomic<bool> stop{false};
  std::atomic<bool> robot_done{false};
  std::mutex error_mutex;
  std::exception_ptr error;

  void fail(std::exception_ptr e) {
    const std::lock_guard lock(error_mutex);
    if (!error) error = std::move(e);
    stop = true;
  }
};

void sleepUntil(const teleop::Clock& clock, TimeNs t) {
  const TimeNs wait = std::min(t, clock.now() + kPollNs) - clock.now();
  if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
}

/// Runs `body` between the start-up latches; any exception stops both sides.
template <typename Setup, typename Body>
void side(Shared& shared, Setup setup, Body body) {
  bool counted = false;
  try {
    auto stage = setup();
    shared.ready.count_down();
    counted = true;
    shared.go.wait();
    if (!shared.stop) body(stage);
  } catch (...) {
    shared.fail(std::current_exception());
    if (!counted) shared.ready.count_down();
  }
}

}  // namespace

PipelineResult runRealtime(const PipelineOptions& options, const FrameSink& sink) {
  return runRealtime(makePipelineParts(options), options, sink);
}

PipelineResult runRealtime(const PipelineParts& parts, const PipelineOptions& options,
                           const FrameSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();
  // OpenCV creates the operators behind its matrix expressions (cv::Mat::zeros, ...) on first use,
  // with an unlocked check of the pointer it then sets under a lock: two threads using them first
  // at once race (ThreadSanitizer saw it as the two sides build their renderers). Used once here,
  // before the threads start, they exist before either side needs them.
  (void)cv::Mat(cv::Mat::zeros(1, 1, CV_8UC1));
  Shared shared(parts, options);
  const int gl_width = 2 * parts.world.rig.left.width;
  const int gl_height = parts.world.rig.left.height;
  const TimeNs end = parts.end;
  std::vector<FrameMetrics> frames;
  WorldInfo world;  ///< the console thread's scorer's, set as it finishes
  std::vector<PredictorToolInfo> predictor_fit;                            ///< likewise
  std::vector<std::pair<std::string, std::size_t>> tissue_depth_displays;  ///< likewise
  std::vector<std::pair<std::string, std::size_t>> frame_camera_displays;  ///< likewise
  std::vector<std::pair<std::string, std::size_t>> view_displays;          ///< likewise
  std::optional<PredictorToolInfo> camera_predictor_fit;                   ///< likewise
  sarpd::console::RejectedInputs rejected;
  std::size_t nan_in_commands = 0;

  // The robot: commands as they arrive, a camera frame every frame period (the latest due one
  // when it is late), sent back through the delay.
  std::thread robot_thread([&] {
    side(
        shared,
        [&] {
          auto context = std::make_unique<render::GlContext>(
              render::GlContextOptions{.width = gl_width, .height = gl_height});
          return std::pair{std::move(context), parts.make_robot()};
        },
        [&](auto& stage) {
          RobotSide& robot = *stage.second;
          const teleop::Clock& clock = *shared.clock;
          RobotFaults faults(parts.faults);
          while (!shared.stop) {
            const TimeNs now = clock.now();
            if (now > end) break;
            for (const auto& envelope : shared.to_robot.receive(now))
              robot.command(envelope.payload, now);
            for (const auto& envelope : shared.camera_to_robot.receive(now))
              robot.commandCamera(envelope.payload, now);
            robot.advance(now);
            const std::optional<TimeNs> due = robot.nextFrameTime();
            if (!due) break;
            if (*due <= now) {
              RobotFrame frame = robot.capture(now);
              (void)shared.truth_to_console.send(frame, now, now);
              if (std::optional<RobotFrame> sent = faults.apply(std::move(frame)))
                (void)shared.to_console.send(std::move(*sent), now, now);
            }
            sleepUntil(clock,
                       std::min({robot.nextFrameTime().value_or(kNever),
                                 shared.to_robot.nextDeliveryTime().value_or(kNever),
                                 shared.camera_to_robot.nextDeliveryTime().value_or(kNever)}));
          }
        });
    shared.robot_done = true;
  });

  // The console: master samples at the control rate, each arriving frame checked and the newest
  // displayed; the scorer beside it judges what it showed.
  struct ConsoleStage {
    std::unique_ptr<render::GlContext> context;
    std::unique_ptr<CommandSource> commands;
    std::unique_ptr<sarpd::console::Console> console;
    std::unique_ptr<RunScorer> scorer;
  };
  std::thread console_thread([&] {
    side(
        shared,
        [&] {
          ConsoleStage stage;
          stage.context = std::make_unique<render::GlContext>(
              render::GlContextOptions{.width = gl_width, .height = gl_height});
          stage.commands = parts.make_commands();
          stage.console =
              std::make_unique<sarpd::console::Console>(consoleConfig(parts, options, true));
          stage.scorer = std::make_unique<RunScorer>(parts.world, options.delay_s);
          return stage;
        },
        [&](ConsoleStage& stage) {
          sarpd::console::Console& console = *stage.console;
          RunScorer& scorer = *stage.scorer;
          const teleop::Clock& clock = *shared.clock;
          const TimeNs period = teleop::secondsToNs(1.0 / parts.control_rate_hz);
          DisplayPacer pacer(teleop::secondsToNs(1.0 / parts.frame_rate_hz));
          TimeNs next_master = 0;
          TimeNs arrived_at = 0;  ///< when the newest good frame arrived (its display latency)
          DemoVideo video(teleop::secondsToNs(0.5 * options.delay_s), end, sink);
          while (!shared.stop) {
            const TimeNs now = clock.now();
            if (now > end) break;
            if (now >= next_master) {
              ConsoleCommand command = stage.commands->at(now);
              sendThrough(console, command);
              nan_in_commands += nonFiniteValues(command.targets);
              (void)shared.to_robot.send(std::move(command.targets), now, now);
              if (command.camera) {
                if (const std::optional<kinematics::EcmJoints> sent =
                        console.camera(*command.camera, now))
                  (void)shared.camera_to_robot.send(*sent, now, now);
              }
              next_master = (now / period + 1) * period;  // samples missed while busy are skipped
            }
            for (const auto& envelope : shared.truth_to_console.receive(now)) {
              scorer.score(envelope.payload);
              video.taken(envelope.payload.stamp, envelope.payload.left, envelope.payload.right);
            }
            // Every frame is checked; only the newest good one is worth showing.
            for (const auto& envelope : shared.to_console.receive(now)) {
              if (console.receive(envelope.payload, now) == sarpd::console::FrameRejection::kNone) {
                scorer.accepted(envelope.payload.truth);
                arrived_at = envelope.deliver_at;
              }
            }
            const bool fresh = console.hasNewFrame();
            if (console.hasFrame() && pacer.displayNow(now, fresh)) {
              FrameMetrics& shown = scorer.displayed(console.display(now));
              pacer.displayed(now, fresh);
              if (fresh) shown.display_latency = teleop::nsToSeconds(clock.now() - arrived_at);
              if (sink) {
                const sarpd::console::DelayedFrame& frame = console.shownFrame();
                video.displayed(now, console.readSideBySide(), frame.left, frame.right);
              }
            }
            (void)console.takeEvents();  // what a log would say; the metrics have it all
            TimeNs wake =
                std::min(next_master, shared.to_console.nextDeliveryTime().value_or(kNever));
            wake = std::min(wake, shared.truth_to_console.nextDeliveryTime().value_or(kNever));
            if (console.hasFrame())
              wake = std::min(wake, pacer.due(console.hasNewFrame()).value_or(kNever));
            sleepUntil(clock, wake);
          }
          // What the robot sent before the end still scores the predictions shown before it.
          while (!shared.robot_done && !shared.stop)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          for (const auto& envelope : shared.truth_to_console.receive(kNever)) {
            scorer.score(envelope.payload);
            video.taken(envelope.payload.stamp, envelope.payload.left, envelope.payload.right);
          }
          video.finish();
          rejected = console.rejections();
          frames = scorer.takeFrames();
          world = scorer.world(parts.run.seed);
          predictor_fit = scorer.predictorFit();
          tissue_depth_displays = scorer.tissueDepthDisplays();
          frame_camera_displays = scorer.frameCameraDisplays();
          view_displays = scorer.viewDisplays();
          camera_predictor_fit = scorer.cameraPredictorFit();
        });
  });

  shared.ready.wait();
  shared.clock.emplace();  // time 0: both sides are ready
  shared.go.count_down();
  robot_thread.join();
  console_thread.join();
  if (shared.error) std::rethrow_exception(shared.error);

  PipelineResult result;
  MetricsAccumulator accumulator(MetricsOptions{.warmup_s = options.warmup_s});
  for (const FrameMetrics& fm : frames)
    accumulator.add(fm);
  result.summary = accumulator.summary();
  result.frames = std::move(frames);
  result.run = parts.run;
  result.run.world = std::move(world);
  result.run.predictor_fit = std::move(predictor_fit);
  result.run.tissue_depth_displays = std::move(tissue_depth_displays);
  result.run.frame_camera_displays = std::move(frame_camera_displays);
  result.run.view_displays = std::move(view_displays);
  result.run.camera_predictor_fit = std::move(camera_predictor_fit);
  result.timing.mode = "realtime";
  result.timing.simulated_s = teleop::nsToSeconds(end);
  result.timing.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.faults = faultResult(parts, options, result.frames, rejected, nan_in_commands,
                              shared.to_robot.stats(), shared.to_console.stats());
  return result;
}

}  // namespace sarpd::sim

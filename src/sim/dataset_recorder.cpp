#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/dataset_recorder.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/simulated_robot.hpp>
#include <sarpd/sim/zero_delay_drive.hpp>

namespace sarpd::sim {

void RecordOptions::validate() const {
  constexpr const char* kOptions = "RecordOptions";
  if (!std::isfinite(duration_s) || duration_s <= 0.0 || duration_s > 3600.0)
    throw Error::inOptions(kOptions, "duration_s",
                           fmt::format("must be in (0, 3600] s, got {}", duration_s));
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz <= 0.0 || frame_rate_hz > 240.0)
    throw Error::inOptions(kOptions, "frame_rate_hz",
                           fmt::format("must be in (0, 240] Hz, got {}", frame_rate_hz));
  if (!std::isfinite(control_rate_hz) || control_rate_hz < 100.0 || control_rate_hz > 10000.0)
    throw Error::inOptions(kOptions, "control_rate_hz",
                           fmt::format("must be in [100, 10000] Hz, got {}", control_rate_hz));
  writer.validate();
}

RecordResult recordDataset(const RecordOptions& options, const std::filesystem::path& out,
                           const std::function<void(double)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  options.validate();
  ScenarioOptions so;
  so.name = options.scenario;
  so.seed = options.seed;
  so.handeye_error_mm = options.handeye_error_mm;
  so.handeye_error_deg = options.handeye_error_deg;
  so.wrist_offset_deg = options.wrist_offset_deg;
  so.image_width = options.image_width;
  so.image_height = options.image_height;
  so.calibration = options.calibration;
  so.calibrated_handeyes = options.calibrated_handeyes;
  so.world = options.world;
  so.tissue_fold = options.tissue_fold;
  const Scenario scenario = makeScenario(so);  // validates
  TimeNs end = teleop::secondsToNs(options.duration_s);
  if (!scenario.davinci.empty()) end = std::min(end, scenario.length);

  const DatasetInfo info{.scenario = scenario.world.scenario,
                         .seed = options.seed,
                         .frame_rate_hz = options.frame_rate_hz,
                         .control_rate_hz = options.control_rate_hz,
                         .handeye_error_mm = options.handeye_error_mm,
                         .handeye_error_deg = options.handeye_error_deg};
  DatasetWriter writer(out, info, scenario.world, options.writer);  // refuses a used --out

  render::GlContext context(
      {.width = 2 * scenario.world.rig.left.width, .height = scenario.world.rig.left.height});
  // No delay while recording: replay adds it (dataset.hpp).
  SimulatedRobotOptions robot_options;
  robot_options.frame_rate_hz = options.frame_rate_hz;
  robot_options.seed = options.seed;
  {
    SimulatedRobot at_rest(scenario.world, scenario.events, robot_options);
    writer.addRestFrame(at_rest.capture(0));
  }
  SimulatedRobot robot(scenario.world, scenario.events, robot_options);
  const std::unique_ptr<CommandSource> commands = scenario.commands();

  RecordResult result;
  ZeroDelayDrive drive;
  drive.arms = scenario.consoleArms();
  drive.control_period = teleop::secondsToNs(1.0 / options.control_rate_hz);
  drive.end = end;
  drive.on_command = [&](const ConsoleCommand& command) {
    writer.addCommand(command);
    ++result.commands;
  };
  drive.on_frame = [&](RobotFrame&& frame) {
    const TimeNs t = frame.stamp;
    writer.addFrame(std::move(frame));
    ++result.frames;
    if (progress) progress(teleop::nsToSeconds(t) / teleop::nsToSeconds(end));
    return true;
  };
  driveWithoutDelay(robot, *commands, drive);
  result.image_bytes = writer.imageBytes();
  result.dir = writer.finish(end);
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sarpd::sim

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/dataset_robot.hpp>
#include <sarpd/sim/pipeline.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/simulated_robot.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kOptions = "PipelineOptions";

void requireInRange(double v, double lo, double hi, const char* field, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw Error::inOptions(kOptions, field,
                           fmt::format("must be in [{}, {}] {}, got {}", lo, hi, unit, v));
}

RunInfo runInfo(const PipelineOptions& o, const WorldSetup& world, std::uint64_t seed) {
  RunInfo run;
  run.scenario = world.scenario;
  run.seed = seed;
  run.delay_s = o.delay_s;
  run.prediction_enabled = o.prediction;
  run.tracking_enabled = o.tracking;
  run.predictor = teleop::toString(o.predictor);
  run.ecm = std::string(toString(o.ecm));
  run.view = std::string(console::toString(o.view));
  for (const ArmSetup& arm : world.arms)
    run.tool_names.push_back(arm.name);
  return run;
}

PipelineParts fromScenario(const PipelineOptions& o) {
  ScenarioOptions so;
  so.name = o.scenario;
  so.seed = o.seed;
  so.handeye_error_mm = o.handeye_error_mm;
  so.handeye_error_deg = o.handeye_error_deg;
  so.wrist_offset_deg = o.wrist_offset_deg;
  so.image_width = o.image_width;
  so.image_height = o.image_height;
  so.calibration = o.calibration;
  so.calibrated_handeyes = o.calibrated_handeyes;
  so.world = o.world;
  so.tissue_fold = o.tissue_fold;
  so.ecm = o.ecm;
  auto scenario = std::make_shared<const Scenario>(makeScenario(so));
  PipelineParts parts;
  parts.world = scenario->world;
  parts.console_arms = scenario->consoleArms();
  parts.run = runInfo(o, parts.world, o.seed);
  parts.frame_rate_hz = o.frame_rate_hz;
  parts.control_rate_hz = o.control_rate_hz;
  parts.half_delay = teleop::secondsToNs(0.5 * o.delay_s);
  parts.end = teleop::secondsToNs(o.duration_s);
  // A recording has its own length; the scripted surgeon rests at the end of the script.
  if (!scenario->davinci.empty()) parts.end = std::min(parts.end, scenario->length);
  // The parts outlive this function and may be used from another thread: they share the
  // scenario (read-only) instead of copying the recording into each closure.
  parts.make_commands = [scenario] { return scenario->commands(); };
  const std::vector<std::string> arm_names = parts.world.armNames();
  parts.faults = o.faults;
  std::vector<OcclusionWindow> occlusions = o.occlusions;
  for (OcclusionWindow& w : parts.faults.occlusions) {
    if (w.arm.empty()) w.arm = arm_names.at(0);
    occlusions.push_back(w);
  }
  for (const OcclusionWindow& w : occlusions)
    (void)occludedArmIndex(w, arm_names);  // an unknown arm is an error now, not at the first frame
  const SimulatedRobotOptions robot{.frame_rate_hz = o.frame_rate_hz,
                                    .half_delay = parts.half_delay,
                                    .seed = o.seed,
                                    .occlusions = std::move(occlusions),
                                    .occluder = {}};
  parts.make_robot = [scenario, robot]() -> std::unique_ptr<RobotSide> {
    return std::make_unique<SimulatedRobot>(scenario->world, scenario->events, robot);
  };
  return parts;
}

PipelineParts fromDataset(const PipelineOptions& o) {
  auto dataset = std::make_shared<const Dataset>(readDataset(o.dataset));
  PipelineParts parts;
  parts.world = dataset->world;
  setCalibratedHandEyes(parts.world, o.calibrated_handeyes);
  parts.console_arms = consoleArms(parts.world);  // replay sends the recorded targets
  parts.run = runInfo(o, parts.world, dataset->seed);
  parts.frame_rate_hz = dataset->frame_rate_hz;
  parts.control_rate_hz = dataset->control_rate_hz;
  parts.half_delay = teleop::secondsToNs(0.5 * o.delay_s);
  parts.end = std::min(teleop::secondsToNs(o.duration_s), dataset->duration);
  parts.make_commands = [dataset] { return std::make_unique<RecordedCommands>(dataset->commands); };
  const TimeNs half_delay = parts.half_delay;
  parts.make_robot = [dataset, half_delay]() -> std::unique_ptr<RobotSide> {
    return std::make_unique<DatasetRobot>(dataset, half_delay);
  };
  parts.faults = o.faults;  // validate() refused occlusions
  return parts;
}

/// The master's faults wrap the command source.
void addMasterFaults(PipelineParts& parts) {
  if (parts.faults.master_nan.empty()) return;
  parts.make_commands = [inner = std::move(parts.make_commands),
                         windows = parts.faults.master_nan]() -> std::unique_ptr<CommandSource> {
    return std::make_unique<FaultyCommands>(inner(), windows);
  };
}

}  // namespace

void PipelineOptions::validate() const {
  requireInRange(delay_s, 0.0, 60.0, "delay_s", "s");
  if (!std::isfinite(duration_s) || duration_s <= 0.0 || duration_s > 3600.0)
    throw Error::inOptions(kOptions, "duration_s",
                           fmt::format("must be in (0, 3600] s, got {}", duration_s));
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz <= 0.0 || frame_rate_hz > 240.0)
    throw Error::inOptions(kOptions, "frame_rate_hz",
                           fmt::format("must be in (0, 240] Hz, got {}", frame_rate_hz));
  requireInRange(control_rate_hz, 100.0, 10000.0, "control_rate_hz", "Hz");
  requireInRange(handeye_error_mm, 0.0, 100.0, "handeye_error_mm", "mm");
  requireInRange(handeye_error_deg, 0.0, 90.0, "handeye_error_deg", "deg");
  requireInRange(wrist_offset_deg, 0.0, 10.0, "wrist_offset_deg", "deg");
  requireInRange(warmup_s, 0.0, 3600.0, "warmup_s", "s");
  if (dataset.empty()) {  // a dataset brings its own scenario and rig
    const auto& names = scenarioNames();
    if (std::find(names.begin(), names.end(), scenario) == names.end())
      throw Error::inOptions(kOptions, "scenario",
                             fmt::format("unknown scenario '{}'; expected one of: {}", scenario,
                                         fmt::join(names, ", ")));
    if (calibration.empty())
      throw Error::inOptions(kOptions, "calibration", "the endoscope calibration file is not set");
    world.validate();
  } else if (!occlusions.empty()) {
    throw Error::inOptions(kOptions, "occlusions",
                           "a dataset's images are recorded: occlusions need the simulator");
  }
  for (const OcclusionWindow& w : occlusions)
    w.validate();
  faults.validate();
  if (!faults.empty()) {
    if (!dataset.empty() && !faults.occlusions.empty())
      throw Error::inOptions(kOptions, "faults",
                             fmt::format("the schedule '{}' hides a tool: occlusions need the "
                                         "simulator, not a dataset",
                                         faults.name));
    const double needed = faults.lastEnd() + 0.5 * delay_s + 1.5;
    if (duration_s < needed)
      throw Error::inOptions(
          kOptions, "duration_s",
          fmt::format("the fault schedule '{}' ends at {} s; with d = {} s the run needs at least "
                      "{} s to time the recovery, got {}",
                      faults.name, faults.lastEnd(), delay_s, needed, duration_s));
  }
}

PipelineParts makePipelineParts(const PipelineOptions& options) {
  options.validate();
  PipelineParts parts = options.dataset.empty() ? fromScenario(options) : fromDataset(options);
  addMasterFaults(parts);
  return parts;
}

}  // namespace sarpd::sim

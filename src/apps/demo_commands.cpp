// `sarpd demo`: the simulator pipeline end to end (issue 5), lock-step or real time, writing the
// demo video, metrics.json, timing.json and report.md with its plots.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/pipeline.hpp>
#include <sarpd/sim/scenario.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"

namespace sarpd::apps {

namespace {

struct DemoArgs {
  std::string out = "demo-out";
  double delay_s = 1.0;
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  std::string scenario = "peg-transfer";
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  double wrist_offset_deg = 0.5;
  std::string image_size;  ///< empty: the calibration's
  bool no_prediction = false;
  bool no_tracking = false;
  bool realtime = false;
  std::string calibration = kDefaultCalibrationFile;
};

void runDemo(const DemoArgs& args) {
  const auto& names = sim::scenarioNames();
  if (std::find(names.begin(), names.end(), args.scenario) == names.end())
    throw Error(fmt::format("--scenario: unknown scenario '{}'; expected one of: {}", args.scenario,
                            fmt::join(names, ", ")));
  if (!std::isfinite(args.delay_s) || args.delay_s < 0.0)
    throw Error(
        fmt::format("--delay: must be a finite number of seconds >= 0, got {}", args.delay_s));
  if (!std::isfinite(args.duration_s) || args.duration_s <= 0.0)
    throw Error(fmt::format("--duration: must be > 0 seconds, got {}", args.duration_s));

  sim::PipelineOptions options;
  options.scenario = args.scenario;
  options.delay_s = args.delay_s;
  options.duration_s = args.duration_s;
  options.seed = args.seed;
  options.handeye_error_mm = args.handeye_error_mm;
  options.handeye_error_deg = args.handeye_error_deg;
  options.wrist_offset_deg = args.wrist_offset_deg;
  if (!args.image_size.empty()) {
    const cv::Size size = parseSize(args.image_size, "--image-size");
    options.image_width = size.width;
    options.image_height = size.height;
  }
  options.prediction = !args.no_prediction;
  options.calibration = args.calibration;
  options.validate();  // before anything is written
  if (!args.no_tracking)
    std::fputs(
        "sarpd demo: note: tool tracking is not implemented yet; the console uses the "
        "calibrated hand-eye (as with --no-tracking)\n",
        stderr);
  runPipelineAndWrite(options, args.realtime, args.out, "sarpd demo");
}

}  // namespace

void addDemoCommands(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "simulated teleoperation under delay with the predictive display: video, metrics, "
      "report");
  sub->add_option("--out", args->out, "output folder (default demo-out)");
  sub->add_option("--delay", args->delay_s, "round-trip delay d in seconds (default 1.0)");
  sub->add_option("--duration", args->duration_s,
                  "simulated seconds (default 30; davinci-replay: at most the recording's 12.4)");
  sub->add_option("--seed", args->seed, "seed of the run (default 1)");
  sub->add_option("--scenario", args->scenario,
                  "peg-transfer (default) or davinci-replay (the recorded da Vinci motion)");
  sub->add_option("--handeye-error-mm", args->handeye_error_mm,
                  "calibrated vs true hand-eye translation (default 8)");
  sub->add_option("--handeye-error-deg", args->handeye_error_deg,
                  "calibrated vs true hand-eye rotation (default 4)");
  sub->add_option("--image-size", args->image_size,
                  "the endoscope's images, e.g. 1920x1080 for an HD rig: the calibration's "
                  "lenses on a resampled sensor (default: the calibration's size)");
  sub->add_option("--wrist-offset-deg", args->wrist_offset_deg,
                  "true vs measured wrist joints, at most this much each (default 0.5)");
  sub->add_flag("--no-prediction", args->no_prediction, "show the delayed images only");
  sub->add_flag("--no-tracking", args->no_tracking,
                "use the calibrated hand-eye (the only mode until the tracker exists)");
  sub->add_flag("--realtime", args->realtime,
                "real time: robot and console on their own threads on the wall clock");
  sub->add_option("--calibration", args->calibration,
                  "OpenCV stereo calibration of the endoscope, T in mm (default: the recorded "
                  "da Vinci rig)");
  sub->callback([args] { runDemo(*args); });
}

}  // namespace sarpd::apps

// `sarpd demo`: the simulator pipeline end to end (issue 5), lock-step or real time, writing the
// demo video, metrics.json, timing.json and report.md with its plots.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/pipeline.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"
#include "world_args.hpp"

namespace sarpd::apps {

namespace {

struct DemoArgs {
  std::string out = "demo-out";
  double delay_s = 1.0;
  WorldArgs world;
  bool no_prediction = false;
  TrackingArgs tracking;
  std::string predictor = "setpoint";
  bool realtime = false;
  std::vector<std::string> occlusions;  ///< ARM:START:DURATION
  std::string faults = "none";          ///< a fault schedule's name
};

void runDemo(const DemoArgs& args) {
  args.world.check();
  if (!std::isfinite(args.delay_s) || args.delay_s < 0.0)
    throw Error(
        fmt::format("--delay: must be a finite number of seconds >= 0, got {}", args.delay_s));
  sim::PipelineOptions options;
  args.world.applyTo(options);
  options.delay_s = args.delay_s;
  options.prediction = !args.no_prediction;
  args.tracking.applyTo(options);
  options.predictor = parsePredictorModel(args.predictor);
  for (const std::string& o : args.occlusions)
    options.occlusions.push_back(sim::parseOcclusion(o));
  try {
    options.faults = sim::scheduleByName(args.faults);
  } catch (const Error& e) {
    throw Error(fmt::format("--faults: {}", e.what()));
  }
  options.validate();  // before anything is written
  runPipelineAndWrite(options, args.realtime, args.out, "sarpd demo");
}

}  // namespace

void addDemoCommands(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "simulated teleoperation under delay with the predictive display: video, metrics, "
      "report");
  sub->add_option("--out", args->out, "output folder")->capture_default_str();
  sub->add_option("--delay", args->delay_s, "round-trip delay d in seconds")->capture_default_str();
  addWorldOptions(*sub, args->world);
  sub->add_flag("--no-prediction", args->no_prediction, "show the delayed images only");
  addTrackingOptions(*sub, args->tracking);
  addPredictorOption(*sub, args->predictor);
  sub->add_option("--occlude", args->occlusions,
                  "hide an arm's tool behind a flap of tissue: ARM:START:DURATION in seconds of "
                  "robot time, e.g. PSM1:4:2 (repeatable)");
  sub->add_option("--faults", args->faults,
                  fmt::format("inject a fault schedule ({}): storm is a bad link, "
                              "3 s outages each way, frozen, black and dropped frames, NaN "
                              "joints and commands, an occluded tool (docs/faults.md); needs "
                              "--duration of at least 27 s + d/2 + 1.5 s",
                              fmt::join(sim::faultScheduleNames(), ", ")))
      ->capture_default_str();
  sub->add_flag("--realtime", args->realtime,
                "real time: robot and console on their own threads on the wall clock");
  sub->callback([args] { runDemo(*args); });
}

}  // namespace sarpd::apps

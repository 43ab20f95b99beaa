// `sarpd replay DATASET`: the console side of the pipeline on a recorded dataset (the delay
// applied on replay), writing the same outputs as `sarpd demo`.

#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/pipeline.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"
#include "world_args.hpp"

namespace sarpd::apps {

namespace {

struct ReplayArgs {
  std::string dataset;
  std::string out = "replay-out";
  double delay_s = 1.0;
  bool no_prediction = false;
  TrackingArgs tracking;
  std::string predictor = "setpoint";
  std::vector<std::string> handeye_files;
};

void runReplay(const ReplayArgs& args) {
  if (!std::isfinite(args.delay_s) || args.delay_s < 0.0)
    throw Error(
        fmt::format("--delay: must be a finite number of seconds >= 0, got {}", args.delay_s));
  sim::PipelineOptions options;
  options.dataset = args.dataset;
  options.delay_s = args.delay_s;
  options.duration_s = 3600.0;  // the dataset's own length
  options.prediction = !args.no_prediction;
  args.tracking.applyTo(options);
  options.predictor = parsePredictorModel(args.predictor);
  options.calibrated_handeyes = readArmHandEyes(args.handeye_files);
  runPipelineAndWrite(options, false, args.out, "sarpd replay");
}

}  // namespace

void addReplayCommands(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand(
      "replay",
      "the console side of the predictive display on a recorded dataset (sarpd sim record): "
      "video, metrics, report");
  sub->add_option("dataset", args->dataset, "dataset folder (docs/datasets.md)")->required();
  sub->add_option("--out", args->out, "output folder")->capture_default_str();
  sub->add_option("--delay", args->delay_s, "round-trip delay d applied on replay")
      ->capture_default_str();
  addHandEyeOption(*sub, args->handeye_files);
  sub->add_flag("--no-prediction", args->no_prediction, "show the delayed images only");
  addTrackingOptions(*sub, args->tracking);
  addPredictorOption(*sub, args->predictor);
  sub->callback([args] { runReplay(*args); });
}

}  // namespace sarpd::apps

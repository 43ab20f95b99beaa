// `sarpd sim record`: a simulated scenario's robot side (and the commands sent to it) written as
// a dataset (docs/datasets.md).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/dataset_recorder.hpp>
#include <sarpd/sim/scenario.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"

namespace sarpd::apps {

namespace {

struct RecordArgs {
  std::string out;
  std::string scenario = "peg-transfer";
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  double wrist_offset_deg = 0.5;
  std::string image_size;  ///< empty: the calibration's
  std::string image_format = "png";
  int jpeg_quality = 95;
  std::string calibration = kDefaultCalibrationFile;
};

void runRecord(const RecordArgs& args) {
  const auto& names = sim::scenarioNames();
  if (std::find(names.begin(), names.end(), args.scenario) == names.end())
    throw Error(fmt::format("--scenario: unknown scenario '{}'; expected one of: {}", args.scenario,
                            fmt::join(names, ", ")));
  if (!std::isfinite(args.duration_s) || args.duration_s <= 0.0)
    throw Error(fmt::format("--duration: must be > 0 seconds, got {}", args.duration_s));
  sim::RecordOptions options;
  options.scenario = args.scenario;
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
  options.calibration = args.calibration;
  options.writer.image_format = args.image_format;
  options.writer.jpeg_quality = args.jpeg_quality;
  Progress progress("sarpd sim record");
  const sim::RecordResult r =
      sim::recordDataset(options, args.out, [&](double f) { progress.update(f); });
  progress.update(1.0);
  std::printf("sarpd sim record: %zu frames, %zu commands, %.1f MB of images in %.1f s; wrote %s\n",
              r.frames, r.commands, static_cast<double>(r.image_bytes) / 1e6, r.wall_s,
              r.dir.string().c_str());
}

}  // namespace

void addSimCommands(CLI::App& app) {
  CLI::App* sim = app.add_subcommand("sim", "the simulator's tools");
  sim->require_subcommand(1);
  auto args = std::make_shared<RecordArgs>();
  CLI::App* record = sim->add_subcommand(
      "record", "record a simulated run's robot side as a dataset (docs/datasets.md)");
  record->add_option("--out", args->out, "dataset folder to create (must not exist)")->required();
  record->add_option("--scenario", args->scenario, "peg-transfer (default) or davinci-replay");
  record->add_option("--duration", args->duration_s,
                     "simulated seconds (default 30; davinci-replay: at most 12.4)");
  record->add_option("--seed", args->seed, "seed of the run (default 1)");
  record->add_option("--handeye-error-mm", args->handeye_error_mm,
                     "calibrated vs true hand-eye translation (default 8)");
  record->add_option("--handeye-error-deg", args->handeye_error_deg,
                     "calibrated vs true hand-eye rotation (default 4)");
  record->add_option("--image-size", args->image_size,
                     "the endoscope's images, e.g. 1920x1080 (default: the calibration's size)");
  record->add_option("--wrist-offset-deg", args->wrist_offset_deg,
                     "true vs measured wrist joints, at most this much each (default 0.5)");
  record->add_option("--image-format", args->image_format,
                     "png (lossless, default) or jpg (about 8x smaller, lossy)");
  record->add_option("--jpeg-quality", args->jpeg_quality, "1-100 for jpg (default 95)");
  record->add_option("--calibration", args->calibration,
                     "OpenCV stereo calibration of the endoscope, T in mm (default: the recorded "
                     "da Vinci rig)");
  record->callback([args] { runRecord(*args); });
}

}  // namespace sarpd::apps

// `sarpd sim record`: a simulated scenario's robot side (and the commands sent to it) written as
// a dataset (docs/datasets.md).

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/dataset_recorder.hpp>
#include <sarpd/sim/handeye_capture.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"
#include "world_args.hpp"

namespace sarpd::apps {

namespace {

struct RecordArgs {
  std::string out;
  WorldArgs world;
  std::string image_format = "png";
  int jpeg_quality = 95;
  // --scenario handeye-calibration
  std::string arm = "PSM1";
  int captures = 20;
  double corner_noise_px = 0.3;
  double mount_tilt_deg = 30.0;
};

void runHandEyeCaptures(const RecordArgs& args) {
  WorldArgs world = args.world;
  world.scenario = "peg-transfer";
  world.check();
  sim::HandEyeCaptureOptions options;
  options.world = world.scenarioOptions();
  options.arm = args.arm;
  options.captures = args.captures;
  options.glare_captures = std::max(1, args.captures / 10);
  options.corner_noise_px = args.corner_noise_px;
  options.mount_tilt_deg = args.mount_tilt_deg;
  Progress progress("sarpd sim record");
  const sim::HandEyeCaptureResult r =
      sim::recordHandEyeCaptures(options, args.out, [&](double f) { progress.update(f); });
  progress.update(1.0);
  std::printf(
      "sarpd sim record: %d hand-eye captures of %s (%d with a glare) in %.1f s; wrote %s\n",
      r.captures, args.arm.c_str(), options.glare_captures, r.wall_s, r.dir.string().c_str());
}

void runRecord(const RecordArgs& args) {
  if (args.world.scenario == "handeye-calibration") {
    runHandEyeCaptures(args);
    return;
  }
  args.world.check();
  sim::RecordOptions options;
  args.world.applyTo(options);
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
  addWorldOptions(*record, args->world);
  record
      ->add_option("--image-format", args->image_format,
                   "png (lossless) or jpg (about 8x smaller, lossy)")
      ->capture_default_str();
  record->add_option("--jpeg-quality", args->jpeg_quality, "1-100 for jpg")->capture_default_str();
  record->add_option("--arm", args->arm, "--scenario handeye-calibration: the arm with the board")
      ->capture_default_str();
  record
      ->add_option("--captures", args->captures,
                   "--scenario handeye-calibration: images (a tenth with a glare)")
      ->capture_default_str();
  record
      ->add_option("--corner-noise-px", args->corner_noise_px,
                   "--scenario handeye-calibration: RMS of the corners' displacement")
      ->capture_default_str();
  record
      ->add_option("--mount-tilt-deg", args->mount_tilt_deg,
                   "--scenario handeye-calibration: the board's tilt on its bracket")
      ->capture_default_str();
  record->callback([args] { runRecord(*args); });
}

}  // namespace sarpd::apps

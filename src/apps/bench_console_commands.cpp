// `sarpd bench console DATASET`: the console's live speed on a recorded dataset replayed at its
// recorded rate, against a pass-through console in the same run (sim/console_bench.hpp).

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/console_bench.hpp>
#include <sarpd/sim/dataset.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

struct BenchConsoleArgs {
  std::string dataset;
  double duration_s = 0.0;
  double tracking_rate_hz = 10.0;
  bool no_tracking = false;
  bool readback = false;
  bool tissue_depth = false;
  bool view_warp = false;
  std::string eyes = "stereo";
  bool json = false;
};

void benchConsole(const BenchConsoleArgs& args) {
  sim::ConsoleBenchOptions options;
  if (!(args.duration_s >= 0.0))
    throw Error(
        fmt::format("--duration: must be >= 0 s (0: the whole dataset), got {}", args.duration_s));
  if (!(args.tracking_rate_hz >= 0.0))
    throw Error(fmt::format("--tracking-rate: must be >= 0 Hz (0: every frame), got {}",
                            args.tracking_rate_hz));
  options.duration_s = args.duration_s;
  options.tracking_rate_hz = args.tracking_rate_hz;
  options.tracking = !args.no_tracking;
  options.readback = args.readback;
  options.tissue_depth = args.tissue_depth;
  options.view_warp = args.view_warp;
  options.eyes = parseTrackingEyes(args.eyes);
  const sim::Dataset dataset = sim::readDataset(args.dataset);
  const sim::ConsoleBenchResult r = sim::benchConsole(dataset, options);
  nlohmann::json out;
  out["size"] = fmt::format("{}x{}", r.width, r.height);
  out["frame_rate_hz"] = r.frame_rate_hz;
  out["duration_s"] = r.duration_s;
  out["warmup_s"] = options.warmup_s;
  out["tracking"] = options.tracking;
  out["tracking_rate_hz"] = options.tracking_rate_hz;
  out["display"] = options.readback ? "present + readback" : "present";
  out["display_fps"] = r.console.display_fps;
  out["arrival_to_display_ms_p50"] = r.console.latency_ms_p50;
  out["arrival_to_display_ms_p95"] = r.console.latency_ms_p95;
  out["frames"] = r.console.frames;
  out["frames_skipped"] = r.console.skipped;
  out["track_hz"] = r.console.track_hz;
  out["passthrough_fps"] = r.passthrough.display_fps;
  out["passthrough_latency_ms_p50"] = r.passthrough.latency_ms_p50;
  out["passthrough_latency_ms_p95"] = r.passthrough.latency_ms_p95;
  out["passthrough_frames_skipped"] = r.passthrough.skipped;
  out["latency_ratio_p50"] = r.passthrough.latency_ms_p50 > 0.0
                                 ? r.console.latency_ms_p50 / r.passthrough.latency_ms_p50
                                 : 0.0;
  // A further replay of the same frames, against the console's run above: its display, its
  // latency and what its extra stage cost.
  const auto put_replay = [&](const std::string& prefix, const sim::ConsoleReplayTiming& t) {
    out[prefix + "_display_fps"] = t.display_fps;
    out[prefix + "_arrival_to_display_ms_p50"] = t.latency_ms_p50;
    out[prefix + "_arrival_to_display_ms_p95"] = t.latency_ms_p95;
    out[prefix + "_frames_skipped"] = t.skipped;
    out[prefix + "_fps_ratio"] =
        r.console.display_fps > 0.0 ? t.display_fps / r.console.display_fps : 0.0;
  };
  if (r.with_tissue) {  // the console's tissue depth on
    put_replay("tissue", *r.with_tissue);
    out["tissue_ms_p50"] = r.with_tissue->tissue_ms_p50;
    out["tissue_ms_p95"] = r.with_tissue->tissue_ms_p95;
  }
  if (r.with_warp) {  // the tissue depth and a warped predicted view at every display
    put_replay("warp", *r.with_warp);
    out["warp_ms_p50"] = r.with_warp->warp_ms_p50;
    out["warp_ms_p95"] = r.with_warp->warp_ms_p95;
    out["warp_tissue_ms_p50"] = r.with_warp->tissue_ms_p50;
  }
  std::cout << (args.json ? out.dump() : out.dump(2)) << '\n';
}

}  // namespace

void addBenchConsoleCommands(CLI::App& app) {
  CLI::App* bench = app.get_subcommand("bench");  // made by addRenderCommands
  auto args = std::make_shared<BenchConsoleArgs>();
  CLI::App* sub = bench->add_subcommand(
      "console",
      "the console's live speed: a dataset's frames replayed at their recorded rate, tracked, "
      "predicted and drawn in stereo, against a pass-through console in the same run");
  sub->add_option("dataset", args->dataset, "dataset folder (docs/datasets.md)")->required();
  sub->add_option("--duration", args->duration_s, "seconds to replay (0: all of the dataset)")
      ->capture_default_str();
  sub->add_option("--tracking-rate", args->tracking_rate_hz,
                  "frames a second given to the tracker, as sarpd_console's (0: every frame)")
      ->capture_default_str();
  sub->add_flag("--no-tracking", args->no_tracking, "the console does not track");
  sub->add_flag("--readback", args->readback,
                "also read both eyes back at each display (sarpd_console's image_ar topics)");
  sub->add_flag("--tissue-depth", args->tissue_depth,
                "also replay with the console's tissue depth on (docs/tissue.md), against the "
                "run without it");
  sub->add_flag("--view-warp", args->view_warp,
                "also replay with the tissue depth and a moving endoscope's predicted view, every "
                "display warped (docs/moving-camera.md), against the run without them");
  sub->add_option("--eyes", args->eyes, "the tracker's eyes: stereo or mono")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "print one JSON object on one line");
  sub->callback([args] { benchConsole(*args); });
}

}  // namespace sarpd::apps

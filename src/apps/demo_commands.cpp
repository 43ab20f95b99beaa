// `sarpd demo`: the lock-step simulator pipeline end to end (issue 5), writing the demo video,
// metrics.json and report.md with its plots.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <unistd.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/report.hpp>
#include <sarpd/sim/video_writer.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "demo-out";
  double delay_s = 1.0;
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  std::string scenario = "peg-transfer";
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  bool no_prediction = false;
  bool no_tracking = false;
  bool realtime = false;
  std::string calibration = kDefaultCalibrationFile;
};

/// A text progress bar: redrawn in place on a terminal, else one line per 10 %.
class Progress {
 public:
  Progress() : tty_(isatty(fileno(stderr)) != 0) {}
  void update(double fraction) {
    const int percent = static_cast<int>(std::floor(100.0 * fraction));
    if (tty_) {
      if (percent == last_) return;
      const int filled = percent / 5;
      std::fputs(fmt::format("\rsarpd demo [{:<20}] {:3d} %",
                             std::string(static_cast<std::size_t>(filled), '#'), percent)
                     .c_str(),
                 stderr);
      if (percent >= 100) std::fputs("\n", stderr);
    } else {
      if (percent / 10 == last_ / 10) return;
      std::fputs(fmt::format("sarpd demo: {} %\n", percent / 10 * 10).c_str(), stderr);
    }
    last_ = percent;
  }

 private:
  bool tty_ = false;
  int last_ = -1;
};

void runDemo(const DemoArgs& args) {
  if (args.realtime)
    throw Error(
        "--realtime: the real-time (threaded, wall-clock) pipeline is not implemented "
        "yet; only the lock-step simulation exists");
  if (args.scenario == "davinci-replay")
    throw Error("--scenario davinci-replay: not implemented yet; only peg-transfer exists so far");
  if (args.scenario != "peg-transfer")
    throw Error(fmt::format("--scenario: unknown scenario '{}'; only peg-transfer exists so far",
                            args.scenario));
  if (!std::isfinite(args.delay_s) || args.delay_s < 0.0)
    throw Error(
        fmt::format("--delay: must be a finite number of seconds >= 0, got {}", args.delay_s));
  if (!std::isfinite(args.duration_s) || args.duration_s <= 0.0)
    throw Error(fmt::format("--duration: must be > 0 seconds, got {}", args.duration_s));

  sim::LockstepPipelineOptions options;
  options.delay_s = args.delay_s;
  options.duration_s = args.duration_s;
  options.seed = args.seed;
  options.handeye_error_mm = args.handeye_error_mm;
  options.handeye_error_deg = args.handeye_error_deg;
  options.prediction = !args.no_prediction;
  options.calibration = args.calibration;
  const sim::LockstepPipeline pipeline(options);  // validates before anything is written

  const fs::path dir = args.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("--out {}: cannot create the output folder ({})", dir.string(),
                            ec ? ec.message() : "not a folder"));
  if (!args.no_tracking)
    std::fputs(
        "sarpd demo: note: tool tracking is not implemented yet; the console uses the "
        "calibrated hand-eye (as with --no-tracking)\n",
        stderr);

  sim::VideoWriter video;
  Progress progress;
  const sim::LockstepResult result = pipeline.run([&](const cv::Mat& frame, double fraction) {
    if (!video.isOpen()) video.open(dir / "demo.mp4", options.frame_rate_hz, frame.size());
    video.write(frame);
    progress.update(fraction);
  });
  progress.update(1.0);
  if (!video.isOpen())
    throw Error("sarpd demo: no frame was displayed (duration shorter than d/2?)");
  const fs::path video_file = video.close();
  if (!video.fallbackMessage().empty())
    std::fputs(fmt::format("sarpd demo: {}\n", video.fallbackMessage()).c_str(), stderr);
  sim::writeMetricsJson(dir / "metrics.json", sim::metricsJson(result.summary, result.run));
  const sim::ReportFiles report = sim::writeReport(dir, result.summary, result.frames, result.run);

  const auto mean = [](const sim::QuantitySummary& q, double scale) {
    return q.all ? fmt::format("{:.3f}", scale * q.all->mean) : std::string("n/a");
  };
  std::printf("sarpd demo: %zu frames in %.1f s wall clock\n", result.frames.size(), result.wall_s);
  std::printf(
      "  prediction IoU mean %s, prediction tip error mean %s mm, kinematics-only tip "
      "error mean %s mm, render %s fps\n",
      mean(result.summary.prediction_iou, 1.0).c_str(),
      mean(result.summary.prediction_tip_error, 1e3).c_str(),
      mean(result.summary.kinematics_only_tip_error, 1e3).c_str(),
      mean(result.summary.render_fps, 1.0).c_str());
  std::printf("  wrote %s, %s, %s\n", video_file.string().c_str(),
              (dir / "metrics.json").string().c_str(), report.report.string().c_str());
}

}  // namespace

void addDemoCommands(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "simulated peg transfer under delay with the predictive display: video, metrics, "
      "report");
  sub->add_option("--out", args->out, "output folder (default demo-out)");
  sub->add_option("--delay", args->delay_s, "round-trip delay d in seconds (default 1.0)");
  sub->add_option("--duration", args->duration_s, "simulated seconds (default 30)");
  sub->add_option("--seed", args->seed, "seed of the run (default 1)");
  sub->add_option("--scenario", args->scenario, "peg-transfer (the only one so far)");
  sub->add_option("--handeye-error-mm", args->handeye_error_mm,
                  "calibrated vs true hand-eye translation (default 8)");
  sub->add_option("--handeye-error-deg", args->handeye_error_deg,
                  "calibrated vs true hand-eye rotation (default 4)");
  sub->add_flag("--no-prediction", args->no_prediction, "show the delayed images only");
  sub->add_flag("--no-tracking", args->no_tracking,
                "use the calibrated hand-eye (the only mode until the tracker exists)");
  sub->add_flag("--realtime", args->realtime, "real-time pipeline (not implemented yet)");
  sub->add_option("--calibration", args->calibration,
                  "OpenCV stereo calibration of the endoscope, T in mm (default: the recorded "
                  "da Vinci rig)");
  sub->callback([args] { runDemo(*args); });
}

}  // namespace sarpd::apps

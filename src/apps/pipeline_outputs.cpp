#include "pipeline_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <system_error>
#include <unistd.h>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/fault_metrics.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/realtime_pipeline.hpp>
#include <sarpd/sim/report.hpp>
#include <sarpd/sim/video_writer.hpp>

namespace sarpd::apps {

namespace fs = std::filesystem;

Progress::Progress(std::string label)
    : label_(std::move(label)), tty_(isatty(fileno(stderr)) != 0) {}

void Progress::update(double fraction) {
  const int percent = static_cast<int>(std::floor(100.0 * fraction));
  if (tty_) {
    if (percent == last_) return;
    const int filled = percent / 5;
    std::fputs(fmt::format("\r{} [{:<20}] {:3d} %", label_,
                           std::string(static_cast<std::size_t>(filled), '#'), percent)
                   .c_str(),
               stderr);
    if (percent >= 100) std::fputs("\n", stderr);
  } else {
    if (percent / 10 == last_ / 10) return;
    std::fputs(fmt::format("{}: {} %\n", label_, percent / 10 * 10).c_str(), stderr);
  }
  last_ = percent;
}

void runPipelineAndWrite(const sim::PipelineOptions& options, bool realtime, const fs::path& out,
                         const std::string& command) {
  const sim::PipelineParts parts = sim::makePipelineParts(options);  // before anything is written
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw Error(fmt::format("--out {}: cannot create the output folder ({})", out.string(),
                            ec ? ec.message() : "not a folder"));

  sim::VideoWriter video;
  Progress progress(command);
  const sim::FrameSink sink = [&](const cv::Mat& frame, double fraction) {
    if (!video.isOpen()) video.open(out / "demo.mp4", parts.frame_rate_hz, frame.size());
    video.write(frame);
    progress.update(fraction);
  };
  const sim::PipelineResult result =
      realtime ? sim::runRealtime(parts, options, sink) : sim::runLockstep(parts, options, sink);
  progress.update(1.0);
  if (!video.isOpen())
    throw Error(fmt::format("{}: no frame was displayed (duration shorter than d/2?)", command));
  const fs::path video_file = video.close();
  if (!video.fallbackMessage().empty())
    std::fputs(fmt::format("{}: {}\n", command, video.fallbackMessage()).c_str(), stderr);
  sim::RunInfo run = result.run;
  run.video = sim::VideoFileInfo{video_file.filename().string(), sim::toString(video.codec())};
  nlohmann::json metrics = sim::metricsJson(result.summary, run);
  if (result.faults) metrics["faults"] = sim::faultsJson(*result.faults);
  {
    sim::MetricsAccumulator every_frame;  // warm-up 0
    for (const sim::FrameMetrics& f : result.frames)
      every_frame.add(f);
    metrics["including_warmup"] = sim::includingWarmupJson(every_frame.summary(), result.run);
  }
  sim::writeMetricsJson(out / "metrics.json", metrics);
  sim::writeMetricsJson(out / "timing.json",
                        sim::timingJson(result.summary, result.run, result.timing));
  const sim::ReportFiles report = sim::writeReport(out, result.summary, result.frames, run);

  const auto mean = [](const sim::QuantitySummary& q, double scale) {
    return q.all ? fmt::format("{:.3f}", scale * q.all->mean) : std::string("n/a");
  };
  std::printf("%s: %s, %zu frames in %.1f s wall clock (%s)\n", command.c_str(),
              result.run.scenario.c_str(), result.frames.size(), result.timing.wall_s,
              result.timing.mode.c_str());
  std::printf(
      "  prediction IoU mean %s, prediction tip error mean %s mm, kinematics-only tip "
      "error mean %s mm, display %s fps, renderer %s fps (wall clock)\n",
      mean(result.summary.prediction_iou, 1.0).c_str(),
      mean(result.summary.prediction_tip_error, 1e3).c_str(),
      mean(result.summary.kinematics_only_tip_error, 1e3).c_str(),
      mean(result.summary.display_fps, 1.0).c_str(), mean(result.summary.render_fps, 1.0).c_str());
  if (result.faults) {
    const sim::FaultSummary& f = *result.faults;
    const std::string recovery =
        f.recovery_s_max ? fmt::format("{:.3f}", *f.recovery_s_max) : std::string("n/a");
    std::printf(
        "  faults '%s': recovery max %s s (%zu of %zu recovered), %zu inputs rejected, "
        "%zu NaN values in the commands sent, %zu displays repeated, %zu stale\n",
        f.schedule.c_str(), recovery.c_str(), f.faults.size() - f.unrecovered, f.faults.size(),
        f.rejected.total(), f.nan_in_commands, f.repeated_frames, f.stale_frames);
  }
  std::printf("  wrote %s, %s, %s, %s\n", video_file.string().c_str(),
              (out / "metrics.json").string().c_str(), (out / "timing.json").string().c_str(),
              report.report.string().c_str());
}

}  // namespace sarpd::apps

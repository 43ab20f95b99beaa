#pragma once

// The demo's written outputs apart from the video: metrics.json and report.md with its PNG plots
// (prediction IoU, tip errors and frames per second over time). Plain data in, files out; the
// files appear complete or not at all: each is written to "<name>.partial" and renamed at the
// end, report.md last, so a report.md on disk always comes with its plots.

#include <filesystem>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <sarpd/sim/metrics.hpp>

namespace sarpd::sim {

struct ReportOptions {
  int plot_width = 960;   ///< px, each PNG
  int plot_height = 540;  ///< px

  /// Throws sarpd::Error naming ReportOptions.<field> unless both sizes are in [200, 8192].
  void validate() const;
};

/// The files writeReport wrote (absolute or as given, inside `dir`).
struct ReportFiles {
  std::filesystem::path report;          ///< report.md
  std::filesystem::path iou_plot;        ///< prediction_iou.png
  std::filesystem::path tip_error_plot;  ///< tip_errors.png
  std::filesystem::path fps_plot;        ///< fps.png
};

/// Writes report.md and its three PNG plots into `dir` (created when missing). `frames` gives the
/// curves (time relative to the first frame); `summary` the table; `run` the header.
/// Throws sarpd::Error naming `dir` when it cannot be created or written; then no report.md and
/// no partial files are left there (an older, complete report.md stays as it was).
/// PLplot keeps global state, so calls are serialised internally; safe from any thread.
ReportFiles writeReport(const std::filesystem::path& dir, const MetricsSummary& summary,
                        const std::vector<FrameMetrics>& frames, const RunInfo& run,
                        const ReportOptions& options = {});

/// Writes `json` (2-space indent, final newline) to `file` atomically, like
/// writeTextFileAtomically.
void writeMetricsJson(const std::filesystem::path& file, const nlohmann::json& json);

/// Writes `content` to "<file>.partial" and renames it over `file`. Throws sarpd::Error naming the
/// file (and its folder) when it cannot be written; the partial file is removed then.
void writeTextFileAtomically(const std::filesystem::path& file, std::string_view content);

}  // namespace sarpd::sim

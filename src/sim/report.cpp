#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <plplot.h>
#include <string>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/plplot_page.hpp>
#include <sarpd/sim/report.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Files that appear complete or not at all.

fs::path partialName(const fs::path& file) {
  fs::path p = file;
  p += ".partial";
  return p;
}

// Files written under "<name>.partial" and renamed, in the order staged, by commit(). Whatever
// was not committed is removed on destruction (an exception on the way out).
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles() {
    std::error_code ignored;
    for (const fs::path& f : staged_)
      fs::remove(partialName(f), ignored);
  }

  void stage(const fs::path& file, std::string_view bytes) {
    const fs::path tmp = partialName(file);
    staged_.push_back(file);  // before opening: a half-written partial file is removed too
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw Error::inFile(folderOf(file), "",
                          fmt::format("cannot write into this folder: cannot create {}: {}",
                                      tmp.filename().string(), std::strerror(errno)));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out)
      throw Error::inFile(tmp.string(), "", fmt::format("write failed: {}", std::strerror(errno)));
  }

  void commit() {
    for (const fs::path& f : staged_) {
      std::error_code ec;
      fs::rename(partialName(f), f, ec);
      if (ec)
        throw Error::inFile(f.string(), "",
                            fmt::format("cannot rename into place: {}", ec.message()));
    }
    staged_.clear();
  }

 private:
  static std::string folderOf(const fs::path& file) {
    const fs::path parent = file.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
  }

  std::vector<fs::path> staged_;
};

void makeFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw Error::inFile(dir.string(), "", fmt::format("cannot create folder: {}", ec.message()));
  if (!fs::is_directory(dir, ec)) throw Error::inFile(dir.string(), "", "not a folder");
}

// ---------------------------------------------------------------------------------------------
// Plots, drawn by PLplot's memcairo device into memory, then encoded by OpenCV. PLplot never
// opens a file itself: its file errors end the process (plexit), ours must be a sarpd::Error.

struct Series {
  std::string label;
  std::vector<double> x;                 // s
  std::vector<std::optional<double>> y;  // gaps where nullopt or not finite
  PLINT colour = 1;                      // cmap0 index, see kPalette
  PLINT style = 1;                       // pllsty pattern, 1 = solid
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> y_range;  // fixed range, else from the data
};

// cmap0: 0 background (white), 1 axes and text (black), then one colour per curve kind.
constexpr std::array<std::array<std::uint8_t, 3>, 9> kPalette{{{255, 255, 255},
                                                               {0, 0, 0},
                                                               {214, 39, 40},
                                                               {31, 119, 180},
                                                               {44, 160, 44},
                                                               {127, 127, 127},
                                                               {255, 127, 14},
                                                               {148, 103, 189},
                                                               {225, 225, 225}}};
constexpr PLINT kRed = 2, kBlue = 3, kGreen = 4, kGrey = 5, kLightGrey = 8;

std::pair<double, double> dataRange(const LinePlot& plot, bool x_axis) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : plot.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      // The time axis spans every frame, so that all plots share it; values only valid samples.
      if (!x_axis && (!s.y[i] || !std::isfinite(*s.y[i]))) continue;
      const double v = x_axis ? s.x[i] : *s.y[i];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (!x_axis) lo = std::min(lo, 0.0);  // errors and rates read best from zero
  if (hi - lo < 1e-9) hi = lo + 1.0;
  if (!x_axis) hi += 0.05 * (hi - lo);
  return {lo, hi};
}

// The curve as runs of consecutive valid samples (a gap breaks the line).
void drawSeries(const Series& s) {
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.size() == 1) {
      plpoin(1, xs.data(), ys.data(), 1);
    } else if (xs.size() > 1) {
      plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    }
    xs.clear();
    ys.clear();
  };
  plcol0(s.colour);
  pllsty(s.style);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (s.y[i] && std::isfinite(*s.y[i])) {
      xs.push_back(s.x[i]);
      ys.push_back(*s.y[i]);
    } else {
      flush();
    }
  }
  flush();
  pllsty(1);
}

void drawLegend(const LinePlot& plot) {
  std::vector<const char*> text;
  std::vector<PLINT> opts, colours, styles, text_colours;
  std::vector<PLFLT> widths;
  for (const Series& s : plot.series) {
    text.push_back(s.label.c_str());
    opts.push_back(PL_LEGEND_LINE);
    colours.push_back(s.colour);
    styles.push_back(s.style);
    text_colours.push_back(1);
    widths.push_back(1.5);
  }
  if (text.empty()) return;
  PLFLT width = 0.0, height = 0.0;
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT, 0.01, 0.01, 0.06, 0, 1, 1, 0,
           0, static_cast<PLINT>(text.size()), opts.data(), 0.8, 0.7, 1.6, 0.0, text_colours.data(),
           text.data(), nullptr, nullptr, nullptr, nullptr, colours.data(), styles.data(),
           widths.data(), nullptr, nullptr, nullptr, nullptr);
}

// The plot as a BGR image of width x height.
void drawLinePlot(const LinePlot& plot);

cv::Mat renderPlot(const LinePlot& plot, int width, int height) {
  return drawPlplotPage(width, height, kPalette, [&] { drawLinePlot(plot); });
}

void drawLinePlot(const LinePlot& plot) {
  plvpor(0.09, 0.97, 0.12, 0.9);
  const auto [x0, x1] = dataRange(plot, true);
  const auto [y0, y1] = plot.y_range ? *plot.y_range : dataRange(plot, false);
  plwind(x0, x1, y0, y1);
  plcol0(kLightGrey);  // the grid first and faint, then the axes over it
  plbox("g", 0.0, 0, "g", 0.0, 0);
  plcol0(1);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pllab(plot.x_label.c_str(), plot.y_label.c_str(), plot.title.c_str());
  bool any = false;
  plwidth(1.5);
  for (const Series& s : plot.series) {
    drawSeries(s);
    any = any || std::any_of(s.y.begin(), s.y.end(), [](auto v) { return v && std::isfinite(*v); });
  }
  plwidth(1.0);
  if (any) {
    drawLegend(plot);
  } else {
    plcol0(1);
    plmtex("t", -3.0, 0.5, 0.5, "not measured in this run");
  }
}

std::string encodePng(const cv::Mat& image, const fs::path& file) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes))
    throw Error::inFile(file.string(), "", "PNG encoding failed");
  return std::string(bytes.begin(), bytes.end());
}

// ---------------------------------------------------------------------------------------------
// The curves.

std::vector<double> timesOf(const std::vector<FrameMetrics>& frames, TimeNs t0) {
  std::vector<double> x;
  x.reserve(frames.size());
  for (const FrameMetrics& f : frames)
    x.push_back(teleop::nsToSeconds(f.t - t0));
  return x;
}

std::string toolLabel(const RunInfo& run, std::size_t i) {
  return i < run.tool_names.size() ? run.tool_names[i] : fmt::format("tool{}", i);
}

Series toolSeries(const std::vector<FrameMetrics>& frames, const std::vector<double>& x,
                  std::size_t tool, std::optional<double> ToolFrameMetrics::*field, double scale,
                  std::string label, PLINT colour) {
  Series s;
  s.label = std::move(label);
  s.x = x;
  s.colour = colour;
  s.style = static_cast<PLINT>(1 + tool % 8);
  for (const FrameMetrics& f : frames) {
    std::optional<double> v;
    if (tool < f.tools.size() && f.tools[tool].*field) v = *(f.tools[tool].*field) * scale;
    s.y.push_back(v);
  }
  return s;
}

Series frameSeries(const std::vector<FrameMetrics>& frames, const std::vector<double>& x,
                   std::optional<double> FrameMetrics::*field, std::string label, PLINT colour) {
  Series s;
  s.label = std::move(label);
  s.x = x;
  s.colour = colour;
  for (const FrameMetrics& f : frames)
    s.y.push_back(f.*field);
  return s;
}

// Only curves with at least one sample, so that the legend lists what is drawn.
void addIfMeasured(LinePlot& plot, Series s) {
  if (std::any_of(s.y.begin(), s.y.end(), [](auto v) { return v.has_value(); }))
    plot.series.push_back(std::move(s));
}

// ---------------------------------------------------------------------------------------------
// report.md.

std::string cell(const std::optional<Statistics>& s, double Statistics::*member, double scale,
                 int decimals) {
  if (!s) return "n/a";
  return fmt::format("{:.{}f}", (*s).*member * scale, decimals);
}

std::string row(const std::string& name, const std::optional<Statistics>& s, double scale,
                int decimals) {
  return fmt::format(
      "| {} | {} | {} | {} | {} | {} |\n", name, cell(s, &Statistics::mean, scale, decimals),
      cell(s, &Statistics::median, scale, decimals), cell(s, &Statistics::p95, scale, decimals),
      cell(s, &Statistics::max, scale, decimals), s ? s->count : 0);
}

std::string markdown(const MetricsSummary& m, const RunInfo& run, const ReportFiles& files) {
  std::string md;
  md += fmt::format("# sarpd demo report: {}\n\n", run.scenario);
  md += fmt::format("- scenario: `{}`, seed {}\n", run.scenario, run.seed);
  md += fmt::format("- delay: {:.3f} s; prediction {}, tracking {}\n", run.delay_s,
                    run.prediction_enabled ? "on" : "off", run.tracking_enabled ? "on" : "off");
  md += fmt::format("- frames: {} ({:.2f} s); summarised: {} from {:.2f} s after the first\n",
                    m.frames, teleop::nsToSeconds(m.last_t - m.first_t), m.frames_summarised,
                    teleop::nsToSeconds(m.summary_from - m.first_t));
  if (run.video)
    md += fmt::format("- video: [{0}]({0}), codec {1}\n", run.video->file, run.video->codec);
  md += "\n| quantity | mean | median | p95 | max | samples |\n";
  md += "| --- | ---: | ---: | ---: | ---: | ---: |\n";
  md += row("prediction IoU", m.prediction_iou.all, 1.0, 3);
  md += row("prediction tip error (mm)", m.prediction_tip_error.all, 1e3, 2);
  md += row("tracking tip error (mm)", m.tracking_tip_error.all, 1e3, 2);
  md += row("kinematics-only tip error (mm)", m.kinematics_only_tip_error.all, 1e3, 2);
  md += row("reprojection error (px)", m.reprojection_error.all, 1.0, 2);
  md += row("display rate (fps)", m.display_fps.all, 1.0, 1);
  md += row("renderer throughput (fps, wall clock)", m.render_fps.all, 1.0, 1);
  md += row("render time per frame (ms, wall clock)", m.render_time.all, 1e3, 2);
  md += row("passthrough fps", m.passthrough_fps.all, 1.0, 1);
  md += row("display latency (ms)", m.display_latency.all, 1e3, 1);
  md +=
      "\nn/a: not measured in this run. All tools pooled; per-tool values are in "
      "metrics.json (keys in docs/metrics.md).\n\n";
  md += "## Plots\n\n";
  md += fmt::format("![prediction IoU over time]({})\n\n", files.iou_plot.filename().string());
  md += fmt::format("![tip errors over time]({})\n\n", files.tip_error_plot.filename().string());
  md += fmt::format("![frames per second over time]({})\n", files.fps_plot.filename().string());
  return md;
}

}  // namespace

void ReportOptions::validate() const {
  auto check = [](int v, const char* field) {
    if (v < 200 || v > 8192)
      throw Error::inOptions("ReportOptions", field,
                             fmt::format("must be in [200, 8192] px, got {}", v));
  };
  check(plot_width, "plot_width");
  check(plot_height, "plot_height");
}

ReportFiles writeReport(const fs::path& dir, const MetricsSummary& summary,
                        const std::vector<FrameMetrics>& frames, const RunInfo& run,
                        const ReportOptions& options) {
  options.validate();
  makeFolder(dir);
  ReportFiles files{dir / "report.md", dir / "prediction_iou.png", dir / "tip_errors.png",
                    dir / "fps.png"};

  TimeNs t0 = 0;
  if (!frames.empty())
    t0 = std::min_element(frames.begin(), frames.end(), [](const auto& a, const auto& b) {
           return a.t < b.t;
         })->t;
  const std::vector<double> x = timesOf(frames, t0);
  std::size_t tools = summary.tools;
  for (const FrameMetrics& f : frames)
    tools = std::max(tools, f.tools.size());

  LinePlot iou{
      "Prediction IoU (predicted vs true silhouette)", "time (s)", "IoU", {}, std::pair{0.0, 1.05}};
  LinePlot tip{"Tool-tip error", "time (s)", "error (mm)", {}, std::nullopt};
  for (std::size_t i = 0; i < tools; ++i) {
    const std::string name = toolLabel(run, i);
    addIfMeasured(iou,
                  toolSeries(frames, x, i, &ToolFrameMetrics::prediction_iou, 1.0, name, kBlue));
    addIfMeasured(tip, toolSeries(frames, x, i, &ToolFrameMetrics::prediction_tip_error, 1e3,
                                  name + " prediction", kRed));
    addIfMeasured(tip, toolSeries(frames, x, i, &ToolFrameMetrics::tracking_tip_error, 1e3,
                                  name + " tracking", kBlue));
    addIfMeasured(tip, toolSeries(frames, x, i, &ToolFrameMetrics::kinematics_only_tip_error, 1e3,
                                  name + " kinematics only", kGrey));
  }
  if (tools > 1)  // one colour per tool reads better than line styles alone
    for (std::size_t i = 0; i < iou.series.size(); ++i)
      iou.series[i].colour = static_cast<PLINT>(kBlue + static_cast<PLINT>(i % 5));
  LinePlot fps{
      "Display rate and renderer throughput", "time (s)", "frames per second", {}, std::nullopt};
  addIfMeasured(fps, frameSeries(frames, x, &FrameMetrics::display_fps, "display rate", kBlue));
  addIfMeasured(fps, frameSeries(frames, x, &FrameMetrics::render_fps,
                                 "stereo AR renderer (wall clock)", kGreen));
  addIfMeasured(fps, frameSeries(frames, x, &FrameMetrics::passthrough_fps, "passthrough", kGrey));

  // Everything is rendered before the first byte is written, and report.md is renamed last.
  StagedFiles staged;
  {
    StagedFiles probe;  // the folder is writable, or fail before the slow part
    probe.stage(files.report, "");
  }
  const int w = options.plot_width, h = options.plot_height;
  staged.stage(files.iou_plot, encodePng(renderPlot(iou, w, h), files.iou_plot));
  staged.stage(files.tip_error_plot, encodePng(renderPlot(tip, w, h), files.tip_error_plot));
  staged.stage(files.fps_plot, encodePng(renderPlot(fps, w, h), files.fps_plot));
  staged.stage(files.report, markdown(summary, run, files));
  staged.commit();
  return files;
}

void writeTextFileAtomically(const fs::path& file, std::string_view content) {
  StagedFiles staged;
  staged.stage(file, content);
  staged.commit();
}

void writeMetricsJson(const fs::path& file, const nlohmann::json& json) {
  writeTextFileAtomically(file, json.dump(2) + "\n");
}

}  // namespace sarpd::sim

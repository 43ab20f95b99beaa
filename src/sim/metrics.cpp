#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {
namespace {

using nlohmann::json;
using Field = std::optional<double> ToolFrameMetrics::*;
using FrameField = std::optional<double> FrameMetrics::*;

// Linear interpolation between closest ranks of sorted samples (numpy's default percentile).
double percentileOfSorted(const std::vector<double>& x, double q) {
  const double h = q * static_cast<double>(x.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= x.size()) return x.back();
  const double f = h - static_cast<double>(i);
  return x[i] + f * (x[i + 1] - x[i]);
}

// Sorts finite samples into `finite`; counts the others.
struct Samples {
  std::vector<double> finite;
  std::size_t non_finite = 0;

  void add(const std::optional<double>& v) {
    if (!v) return;
    if (std::isfinite(*v))
      finite.push_back(*v);
    else
      ++non_finite;
  }
};

std::optional<Statistics> statisticsOf(Samples s) {
  return computeStatistics(std::move(s.finite));
}

std::string toolName(const RunInfo& run, std::size_t i) {
  return i < run.tool_names.size() ? run.tool_names[i] : fmt::format("tool{}", i);
}

// Rounded to 6 decimals, so that the text does not show the last bits of a sum, which depend on
// the summation order and are noise anyway.
json rounded(double v) {
  return std::round(v * 1e6) / 1e6;
}

// "<prefix>_mean", "_median", "_p95", "_min", "_max" (null when never measured), "_count".
void putStatistics(json& out, const std::string& prefix, const std::optional<Statistics>& s,
                   double scale) {
  auto put = [&](const char* name, double Statistics::*member) {
    out[prefix + "_" + name] = s ? rounded((*s).*member * scale) : json(nullptr);
  };
  put("mean", &Statistics::mean);
  put("median", &Statistics::median);
  put("p95", &Statistics::p95);
  put("min", &Statistics::min);
  put("max", &Statistics::max);
  out[prefix + "_count"] = s ? s->count : std::size_t{0};
}

void putQuantity(json& out, const std::string& prefix, const QuantitySummary& q, double scale,
                 const RunInfo& run) {
  putStatistics(out, prefix, q.all, scale);
  out[prefix + "_non_finite"] = q.non_finite;
  for (std::size_t i = 0; i < q.per_tool.size(); ++i)
    putStatistics(out["per_tool"][toolName(run, i)], prefix, q.per_tool[i], scale);
}

json optionalScaled(const std::optional<double>& v, double scale) {
  return v ? rounded(*v * scale) : json(nullptr);
}

json worldJson(const WorldInfo& w) {
  constexpr double kMm = 1e3;
  constexpr double kMs = 1e3;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  json j;
  j["name"] = w.name;
  j["instruments"] = w.instruments ? json(*w.instruments) : json(nullptr);
  j["seed"] = w.seed;
  j["slave_lag_ms"] = optionalScaled(w.slave_lag, kMs);
  j["joint_tracking_error_rms_deg"] = optionalScaled(w.joint_tracking_error_rms, kDeg);
  j["insertion_tracking_error_rms_mm"] = optionalScaled(w.insertion_tracking_error_rms, kMm);
  j["kinematic_tip_error_rms_mm"] = optionalScaled(w.kinematic_tip_error_rms, kMm);
  j["lens_reprojection_shift_px"] = optionalScaled(w.lens_reprojection_shift_px, 1.0);
  j["look"] = nullptr;
  if (w.look) {
    const LookInfo& l = *w.look;
    j["look"] = {{"background", l.background},
                 {"bench_grey", l.background == "bench" ? json(l.bench_grey) : json(nullptr)},
                 {"light_temperature_k", l.light_temperature_k},
                 {"light_intensity", l.light_intensity},
                 {"haze_density", l.haze_density},
                 {"blur_sigma_px", l.blur_sigma_px},
                 {"noise_sigma", l.noise_sigma},
                 {"jpeg_quality", l.jpeg_quality > 0 ? json(l.jpeg_quality) : json(nullptr)},
                 {"auto_exposure", l.auto_exposure},
                 {"exposure_ms", l.exposure_s > 0.0 ? json(1e3 * l.exposure_s) : json(nullptr)}};
  }
  return j;
}

}  // namespace

std::optional<Statistics> computeStatistics(std::vector<double> samples) {
  if (samples.empty()) return std::nullopt;
  for (const double v : samples)
    if (!std::isfinite(v)) throw Error("computeStatistics: a sample is not finite");
  std::sort(samples.begin(), samples.end());
  Statistics s;
  s.count = samples.size();
  double sum = 0.0;
  for (const double v : samples)
    sum += v;  // sorted order: the same sum for any input order
  s.mean = sum / static_cast<double>(samples.size());
  s.median = percentileOfSorted(samples, 0.5);
  s.p95 = percentileOfSorted(samples, 0.95);
  s.min = samples.front();
  s.max = samples.back();
  return s;
}

namespace {

bool hasStatus(const ToolFrameMetrics& t, tracking::TrackStatus status) {
  return t.tracking_status && *t.tracking_status == status;
}

/// The occlusions of each tool from the frames in display order.
std::vector<OcclusionSummary> occlusionSummaries(const std::vector<FrameMetrics>& frames,
                                                 std::size_t tools) {
  std::vector<OcclusionSummary> out;
  for (std::size_t i = 0; i < tools; ++i) {
    const auto hidden = [&](const FrameMetrics& f) {
      return i < f.tools.size() && f.tools[i].occluded.value_or(false);
    };
    for (std::size_t k = 0; k < frames.size(); ++k) {
      if (!hidden(frames[k]) || (k > 0 && hidden(frames[k - 1]))) continue;
      OcclusionSummary o{.tool = i,
                         .start = frames[k].t,
                         .end = std::nullopt,
                         .lost_after_s = std::nullopt,
                         .reacquired_after_s = std::nullopt};
      std::size_t m = k;
      for (; m < frames.size() && hidden(frames[m]); ++m) {
        if (!o.lost_after_s && hasStatus(frames[m].tools[i], tracking::TrackStatus::kLost))
          o.lost_after_s = teleop::nsToSeconds(frames[m].t - o.start);
      }
      if (m < frames.size()) {
        o.end = frames[m].t;
        for (std::size_t n = m; n < frames.size() && !hidden(frames[n]); ++n) {
          if (i < frames[n].tools.size() &&
              hasStatus(frames[n].tools[i], tracking::TrackStatus::kTracking)) {
            o.reacquired_after_s = teleop::nsToSeconds(frames[n].t - *o.end);
            break;
          }
        }
      }
      out.push_back(o);
    }
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const OcclusionSummary& a, const OcclusionSummary& b) { return a.start < b.start; });
  return out;
}

}  // namespace

void MetricsOptions::validate() const {
  if (!std::isfinite(warmup_s) || warmup_s < 0.0)
    throw Error::inOptions("MetricsOptions", "warmup_s",
                           fmt::format("must be finite and >= 0, got {}", warmup_s));
}

MetricsAccumulator::MetricsAccumulator(MetricsOptions options) : options_(options) {
  options_.validate();
}

void MetricsAccumulator::add(FrameMetrics frame) {
  frames_.push_back(std::move(frame));
}

namespace {

/// One quantity of the tools (`value` of each ToolFrameMetrics), over the tool-frames `keep`
/// takes, pooled and per tool.
template <typename Value, typename Keep>
QuantitySummary toolQuantity(const std::vector<const FrameMetrics*>& used, std::size_t tools,
                             Value value, Keep keep) {
  Samples all;
  std::vector<Samples> each(tools);
  for (const FrameMetrics* f : used)
    for (std::size_t i = 0; i < f->tools.size(); ++i) {
      if (!keep(f->tools[i])) continue;
      const std::optional<double> v = value(f->tools[i]);
      all.add(v);
      each[i].add(v);
    }
  QuantitySummary q;
  q.non_finite = all.non_finite;
  q.all = statisticsOf(std::move(all));
  for (Samples& samples : each)
    q.per_tool.push_back(statisticsOf(std::move(samples)));
  return q;
}

/// The tissue figures of issue 31 (MetricsSummary::visible_iou_covered and the rest).
void summariseTissue(const std::vector<const FrameMetrics*>& used, MetricsSummary& out) {
  const auto covered = [](const ToolFrameMetrics& t) {
    return t.tissue_cover_true && *t.tissue_cover_true >= kCoveredShare;
  };
  const auto summarise = [&](auto value, auto keep) {
    return toolQuantity(used, out.tools, value, keep);
  };
  const auto both = [](const ToolFrameMetrics& t) {
    return t.tissue_cover_true.has_value() && t.tissue_cover_judged.has_value();
  };
  out.visible_iou_covered =
      summarise([](const ToolFrameMetrics& t) { return t.visible_iou; }, covered);
  out.on_top_iou_covered =
      summarise([](const ToolFrameMetrics& t) { return t.prediction_iou; }, covered);
  out.tissue_cover_true =
      summarise([](const ToolFrameMetrics& t) { return t.tissue_cover_true; }, both);
  out.tissue_cover_judged =
      summarise([](const ToolFrameMetrics& t) { return t.tissue_cover_judged; }, both);
  out.tissue_cover_error = summarise(
      [](const ToolFrameMetrics& t) {
        return std::optional<double>(std::abs(*t.tissue_cover_judged - *t.tissue_cover_true));
      },
      both);
  std::size_t covered_judged = 0;
  std::size_t missed = 0;
  std::size_t uncovered = 0;
  std::size_t false_said = 0;
  for (const FrameMetrics* f : used)
    for (const ToolFrameMetrics& t : f->tools) {
      if (covered(t)) ++out.covered_tool_frames;
      if (!both(t)) continue;
      const bool said = *t.tissue_cover_judged >= kSaidBehindShare;
      if (*t.tissue_cover_true >= kCoveredShare) {
        ++covered_judged;
        if (!said) ++missed;
      } else if (*t.tissue_cover_true < kUncoveredShare) {
        ++uncovered;
        if (said) ++false_said;
      }
    }
  if (covered_judged > 0)
    out.tissue_missed_share = static_cast<double>(missed) / static_cast<double>(covered_judged);
  if (uncovered > 0)
    out.tissue_false_share = static_cast<double>(false_said) / static_cast<double>(uncovered);
}

}  // namespace

MetricsSummary MetricsAccumulator::summary() const {
  MetricsSummary out;
  out.frames = frames_.size();
  if (frames_.empty()) return out;
  out.first_t = std::numeric_limits<TimeNs>::max();
  out.last_t = std::numeric_limits<TimeNs>::min();
  for (const FrameMetrics& f : frames_) {
    out.first_t = std::min(out.first_t, f.t);
    out.last_t = std::max(out.last_t, f.t);
    out.tools = std::max(out.tools, f.tools.size());
  }
  out.summary_from = out.first_t + teleop::secondsToNs(options_.warmup_s);

  std::vector<const FrameMetrics*> used;
  for (const FrameMetrics& f : frames_)
    if (f.t >= out.summary_from) used.push_back(&f);
  out.frames_summarised = used.size();

  auto perTool = [&](Field field) {
    return toolQuantity(
        used, out.tools, [field](const ToolFrameMetrics& t) { return t.*field; },
        [](const ToolFrameMetrics&) { return true; });
  };
  auto perFrame = [&](FrameField field) {
    Samples all;
    for (const FrameMetrics* f : used)
      all.add(f->*field);
    QuantitySummary q;
    q.non_finite = all.non_finite;
    q.all = statisticsOf(std::move(all));
    return q;
  };

  out.prediction_iou = perTool(&ToolFrameMetrics::prediction_iou);
  out.prediction_tip_error = perTool(&ToolFrameMetrics::prediction_tip_error);
  out.prediction_joint_tip_error = perTool(&ToolFrameMetrics::prediction_joint_tip_error);
  out.tracking_tip_error = perTool(&ToolFrameMetrics::tracking_tip_error);
  out.kinematics_only_tip_error = perTool(&ToolFrameMetrics::kinematics_only_tip_error);
  out.reprojection_error = perTool(&ToolFrameMetrics::reprojection_error);
  out.opacity = perTool(&ToolFrameMetrics::opacity);
  out.display_fps = perFrame(&FrameMetrics::display_fps);
  out.render_fps = perFrame(&FrameMetrics::render_fps);
  out.render_time = perFrame(&FrameMetrics::render_time);
  out.passthrough_fps = perFrame(&FrameMetrics::passthrough_fps);
  out.display_latency = perFrame(&FrameMetrics::display_latency);
  out.handeye_error_translation = perTool(&ToolFrameMetrics::handeye_error_translation);
  out.handeye_error_rotation = perTool(&ToolFrameMetrics::handeye_error_rotation);
  out.tracking_confidence = perTool(&ToolFrameMetrics::tracking_confidence);
  std::size_t with_status = 0;
  std::size_t tracking = 0;
  std::size_t wrong_locks = 0;
  for (const FrameMetrics* f : used) {
    for (const ToolFrameMetrics& t : f->tools) {
      if (!t.tracking_status) continue;
      ++with_status;
      if (*t.tracking_status != tracking::TrackStatus::kTracking) continue;
      ++tracking;
      if (!t.tracking_tip_error || !std::isfinite(*t.tracking_tip_error)) continue;
      ++out.tracking_frames_scored;
      if (*t.tracking_tip_error > kWrongLockTipError) ++wrong_locks;
    }
  }
  if (with_status > 0)
    out.tracking_share = static_cast<double>(tracking) / static_cast<double>(with_status);
  if (out.tracking_frames_scored > 0)
    out.wrong_lock_share =
        static_cast<double>(wrong_locks) / static_cast<double>(out.tracking_frames_scored);
  out.occlusions = occlusionSummaries(frames_, out.tools);
  summariseTissue(used, out);
  // While the camera moves (issue 31).
  std::vector<const FrameMetrics*> moving;
  for (const FrameMetrics* f : used)
    if (f->camera_moving) moving.push_back(f);
  out.camera_moving_frames = moving.size();
  const auto any = [](const ToolFrameMetrics&) { return true; };
  out.prediction_iou_moving = toolQuantity(
      moving, out.tools, [](const ToolFrameMetrics& t) { return t.prediction_iou; }, any);
  out.tracking_tip_error_moving = toolQuantity(
      moving, out.tools, [](const ToolFrameMetrics& t) { return t.tracking_tip_error; }, any);
  out.camera_ahead = perFrame(&FrameMetrics::camera_ahead_m);
  out.camera_ahead_rotation = perFrame(&FrameMetrics::camera_ahead_rad);
  out.view_no_data_share = perFrame(&FrameMetrics::view_no_data_share);
  out.warp_time = perFrame(&FrameMetrics::warp_time);
  return out;
}

json metricsJson(const MetricsSummary& summary, const RunInfo& run) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < summary.tools; ++i)
    if (!names.insert(toolName(run, i)).second)
      throw Error(fmt::format("metricsJson: tool name \"{}\" appears twice", toolName(run, i)));

  constexpr double kMm = 1e3;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  json j;
  j["scenario"] = run.scenario;
  j["seed"] = run.seed;
  j["delay_s"] = rounded(run.delay_s);
  j["prediction_enabled"] = run.prediction_enabled;
  j["tracking_enabled"] = run.tracking_enabled;
  j["frames"] = summary.frames;
  j["frames_summarised"] = summary.frames_summarised;
  j["duration_s"] = rounded(teleop::nsToSeconds(summary.last_t - summary.first_t));
  j["warmup_s"] = rounded(teleop::nsToSeconds(summary.summary_from - summary.first_t));
  j["tools"] = json::array();
  for (std::size_t i = 0; i < summary.tools; ++i)
    j["tools"].push_back(toolName(run, i));

  json& prediction = j["prediction"];
  prediction["per_tool"] = json::object();
  putQuantity(prediction, "iou", summary.prediction_iou, 1.0, run);
  putQuantity(prediction, "tip_error_mm", summary.prediction_tip_error, kMm, run);
  putQuantity(prediction, "joint_tip_error_mm", summary.prediction_joint_tip_error, kMm, run);
  putQuantity(prediction, "opacity", summary.opacity, 1.0, run);
  // Over the tool-frames the tissue covers by at least kCoveredShare (docs/tissue.md).
  putQuantity(prediction, "visible_iou", summary.visible_iou_covered, 1.0, run);
  putQuantity(prediction, "on_top_iou", summary.on_top_iou_covered, 1.0, run);
  prediction["predictor"] = run.predictor;
  if (!run.predictor_fit.empty()) {
    json& dynamic = prediction["dynamic"];
    dynamic["per_tool"] = json::object();
    for (std::size_t i = 0; i < run.predictor_fit.size(); ++i) {
      const PredictorToolInfo& p = run.predictor_fit[i];
      dynamic["per_tool"][toolName(run, i)] = {
          {"dynamic_share", rounded(p.dynamic_share)},
          {"joints_usable", p.joints_usable},
          {"updates", p.updates},
          {"lag_ms", p.lag_ms ? json(rounded(*p.lag_ms)) : json(nullptr)}};
    }
  }

  json& tracking = j["tracking"];
  tracking["per_tool"] = json::object();
  putQuantity(tracking, "tip_error_mm", summary.tracking_tip_error, kMm, run);
  putQuantity(tracking, "reprojection_error_px", summary.reprojection_error, 1.0, run);
  putQuantity(tracking, "handeye_error_mm", summary.handeye_error_translation, kMm, run);
  putQuantity(tracking, "handeye_error_deg", summary.handeye_error_rotation, kDeg, run);
  putQuantity(tracking, "confidence", summary.tracking_confidence, 1.0, run);
  tracking["tracking_share"] =
      summary.tracking_share ? json(rounded(*summary.tracking_share)) : json(nullptr);
  tracking["wrong_lock_share"] =
      summary.wrong_lock_share ? json(rounded(*summary.wrong_lock_share)) : json(nullptr);
  tracking["wrong_lock_tip_error_mm"] = kWrongLockTipError * kMm;
  // Each occlusion (issue 6: lost while hidden, tracking again within 1 s of showing again).
  tracking["occlusions"] = json::array();
  const auto optional_s = [](const std::optional<double>& s) {
    return s ? json(rounded(*s)) : json(nullptr);
  };
  for (const OcclusionSummary& o : summary.occlusions) {
    tracking["occlusions"].push_back(
        {{"tool", toolName(run, o.tool)},
         {"start_s", rounded(teleop::nsToSeconds(o.start - summary.first_t))},
         {"duration_s",
          o.end ? json(rounded(teleop::nsToSeconds(*o.end - o.start))) : json(nullptr)},
         {"lost_after_s", optional_s(o.lost_after_s)},
         {"reacquired_after_s", optional_s(o.reacquired_after_s)}});
  }

  json& occlusion = j["occlusion"];
  occlusion["per_tool"] = json::object();
  occlusion["covered_share"] = kCoveredShare;
  occlusion["covered_tool_frames"] = summary.covered_tool_frames;
  putQuantity(occlusion, "true_share", summary.tissue_cover_true, 1.0, run);
  putQuantity(occlusion, "judged_share", summary.tissue_cover_judged, 1.0, run);
  putQuantity(occlusion, "share_error", summary.tissue_cover_error, 1.0, run);
  occlusion["depth_status"] = json::object();
  for (const auto& [status, displays] : run.tissue_depth_displays)
    occlusion["depth_status"][status] = displays;
  occlusion["missed_share"] =
      summary.tissue_missed_share ? json(rounded(*summary.tissue_missed_share)) : json(nullptr);
  occlusion["false_share"] =
      summary.tissue_false_share ? json(rounded(*summary.tissue_false_share)) : json(nullptr);

  // The moving endoscope (docs/moving-camera.md).
  json& camera = j["camera"];
  camera["ecm"] = run.ecm;
  camera["view"] = run.view;
  camera["moving_frames"] = summary.camera_moving_frames;
  camera["moving_above_mm"] = kCameraMovingM * kMm;
  camera["moving_above_deg"] = kCameraMovingRad * kDeg;
  camera["per_tool"] = json::object();
  putQuantity(camera, "prediction_iou_moving", summary.prediction_iou_moving, 1.0, run);
  putQuantity(camera, "tracking_tip_error_moving_mm", summary.tracking_tip_error_moving, kMm, run);
  putQuantity(camera, "ahead_mm", summary.camera_ahead, kMm, run);
  putQuantity(camera, "ahead_deg", summary.camera_ahead_rotation, kDeg, run);
  putQuantity(camera, "no_data_share", summary.view_no_data_share, 1.0, run);
  camera["frame_status"] = json::object();
  for (const auto& [status, displays] : run.frame_camera_displays)
    camera["frame_status"][status] = displays;
  camera["view_status"] = json::object();
  for (const auto& [status, displays] : run.view_displays)
    camera["view_status"][status] = displays;
  if (run.camera_predictor_fit) {
    const PredictorToolInfo& p = *run.camera_predictor_fit;
    camera["dynamic"] = {{"dynamic_share", rounded(p.dynamic_share)},
                         {"joints_usable", p.joints_usable},
                         {"updates", p.updates},
                         {"lag_ms", p.lag_ms ? json(rounded(*p.lag_ms)) : json(nullptr)}};
  }

  json& kinematics_only = j["kinematics_only"];
  kinematics_only["per_tool"] = json::object();
  putQuantity(kinematics_only, "tip_error_mm", summary.kinematics_only_tip_error, kMm, run);

  // The display rate on the pipeline's clock: deterministic in lock-step.
  json& render = j["render"];
  putQuantity(render, "fps", summary.display_fps, 1.0, run);

  if (run.world) j["world"] = worldJson(*run.world);
  if (run.video) j["video"] = {{"file", run.video->file}, {"codec", run.video->codec}};
  return j;
}

json includingWarmupJson(const MetricsSummary& all, const RunInfo& run) {
  const json full = metricsJson(all, run);
  json out;
  for (const char* group : {"prediction", "tracking", "kinematics_only"}) {
    out[group] = json::object();
    for (const auto& [key, value] : full[group].items()) {
      const bool mean = key.size() > 5 && key.compare(key.size() - 5, 5, "_mean") == 0;
      if (mean || key == "tracking_share" || key == "wrong_lock_share") out[group][key] = value;
    }
  }
  return out;
}

json timingJson(const MetricsSummary& summary, const RunInfo& run, const TimingInfo& timing) {
  constexpr double kMs = 1e3;
  json j;
  j["mode"] = timing.mode;
  j["scenario"] = run.scenario;
  j["seed"] = run.seed;
  j["frames"] = summary.frames;
  j["frames_summarised"] = summary.frames_summarised;
  j["wall_s"] = rounded(timing.wall_s);
  j["simulated_s"] = rounded(timing.simulated_s);
  // > 1: the run was faster than real time.
  j["realtime_factor"] =
      timing.wall_s > 0.0 ? rounded(timing.simulated_s / timing.wall_s) : json(nullptr);
  json& render = j["render"];
  putQuantity(render, "fps", summary.render_fps, 1.0, run);
  putQuantity(render, "ms", summary.render_time, kMs, run);
  putQuantity(render, "passthrough_fps", summary.passthrough_fps, 1.0, run);
  putQuantity(render, "latency_ms", summary.display_latency, kMs, run);
  return j;
}

}  // namespace sarpd::sim

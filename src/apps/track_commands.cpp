// `sarpd track DATASET --out FILE.json`: the tracker run offline over a recorded dataset (sarpd sim
// record), frame by frame as the console would see the delayed frames, with the evaluation
// against the dataset's ground truth: per frame and summarised, with the demo's metric names. A
// dataset without ground truth (a real recording) is tracked all the same, its figures null.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/frame_sequence.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/tracking_evaluation.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "commands.hpp"
#include "world_args.hpp"

namespace sarpd::apps {

using geometry::Pose;

namespace {

/// --no-acquisition and --no-window-solve, as `track`, `demo` and `replay` spell them.
void addTrackerSwitches(CLI::App& command, bool& no_acquisition, bool& no_window_solve) {
  command.add_flag("--no-acquisition", no_acquisition,
                   "no region-based search for a tool the keypoints' windows miss "
                   "(docs/tracking.md)");
  command.add_flag("--no-window-solve", no_window_solve,
                   "no solve of the hand-eye over the last seconds' keypoints: the EKF alone "
                   "(docs/tracking.md)");
}

tracking::TrackingEyes parseEyes(const std::string& eyes, const char* option) {
  if (eyes == "mono") return tracking::TrackingEyes::kMono;
  if (eyes == "stereo") return tracking::TrackingEyes::kStereo;
  throw Error(fmt::format("{}: mono or stereo, got '{}'", option, eyes));
}

struct TrackArgs {
  std::string dataset;
  std::string out;
  std::string eyes = "stereo";
  bool pnp = false;
  bool no_acquisition = false;
  bool no_window_solve = false;
  double warmup_s = 1.0;
  int max_frames = 0;
  std::vector<std::string> handeye_files;
};

nlohmann::json optionalNumber(const std::optional<double>& v, double scale = 1.0) {
  return v ? nlohmann::json(std::round(*v * scale * 1e4) / 1e4) : nlohmann::json(nullptr);
}

void runTrack(const TrackArgs& args) {
  if (!std::isfinite(args.warmup_s) || args.warmup_s < 0.0)
    throw Error(
        fmt::format("--warmup: must be a finite number of seconds >= 0, got {}", args.warmup_s));
  if (args.max_frames < 0)
    throw Error(fmt::format("--max-frames: must be >= 0, got {}", args.max_frames));
  const tracking::TrackingEyes eyes = parseEyes(args.eyes, "--eyes");
  // The output's folder before the run, not after it; written through a .partial file.
  const std::filesystem::path out_path(args.out);
  const std::filesystem::path out_dir =
      out_path.has_parent_path() ? out_path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(out_dir))
    throw Error(fmt::format("--out: cannot write {}: the folder {} does not exist", args.out,
                            out_dir.string()));
  if (std::filesystem::is_directory(out_path))
    throw Error(fmt::format("--out: {} is a folder; give a file name", args.out));
  sim::Dataset dataset = sim::readDataset(args.dataset);
  sim::setCalibratedHandEyes(dataset.world, readArmHandEyes(args.handeye_files));
  const std::vector<kinematics::Psm> psms = dataset.world.psms();
  const std::vector<tracking::TrackerTool> tools = sim::trackerTools(dataset.world, psms);
  tracking::HandEyeTrackerOptions options;
  options.images.eyes = eyes;
  options.ekf.pnp_initialisation = args.pnp;
  options.acquisition.enabled = !args.no_acquisition;
  options.window.enabled = !args.no_window_solve;
  tracking::HandEyeTracker tracker(dataset.world.rig_calibrated, tools, options);

  sim::MetricsOptions metrics_options;
  metrics_options.warmup_s = args.warmup_s;
  sim::MetricsAccumulator metrics(metrics_options);
  nlohmann::json per_frame = nlohmann::json::array();
  double track_s = 0.0;
  std::size_t tracked_frames = 0;
  const std::size_t count =
      args.max_frames > 0
          ? std::min<std::size_t>(dataset.frames.size(), static_cast<std::size_t>(args.max_frames))
          : dataset.frames.size();
  for (std::size_t f = 0; f < count; ++f) {
    const sim::DatasetFrame& frame = dataset.frames[f];
    const sim::RobotFrame loaded = sim::loadFrame(dataset, frame);
    std::vector<tracking::ToolObservation> observations(psms.size());
    std::vector<kinematics::PsmFk> fk_measured;
    for (std::size_t a = 0; a < psms.size(); ++a) {
      fk_measured.push_back(psms[a].fk(loaded.q[a], loaded.jaw[a]));
      observations[a].fk = fk_measured.back();
    }
    const auto start = std::chrono::steady_clock::now();
    const std::vector<tracking::ToolTrackResult> results =
        tracker.track(loaded.stamp, loaded.left, loaded.right, observations);
    track_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++tracked_frames;

    sim::FrameMetrics fm;
    fm.t = loaded.stamp;
    fm.frame = static_cast<int>(loaded.index);
    fm.tools.resize(psms.size());
    nlohmann::json jf;
    jf["stamp_ns"] = loaded.stamp;
    jf["index"] = loaded.index;
    jf["tools"] = nlohmann::json::array();
    for (std::size_t a = 0; a < psms.size(); ++a) {
      const sim::ArmSetup& arm = dataset.world.arms[a];
      const tracking::ToolTrackResult& r = results[a];
      sim::ToolFrameMetrics& m = fm.tools[a];
      // A recording without ground truth (a real robot's) leaves every figure that needs the
      // truth empty: null in the JSON, n/a in the summary line.
      std::optional<sim::TrackingTruth> truth;
      if (dataset.ground_truth) {
        truth = sim::TrackingTruth{
            arm.truePsm().fk(loaded.truth.q[a], loaded.truth.jaw[a]), arm.T_cam_base_true,
            dataset.world.rig == dataset.world.rig_calibrated
                ? std::nullopt
                : std::optional<camera::CameraModel>(dataset.world.rig.left)};
        sim::evaluateTracking(dataset.world.rig_calibrated.left, fk_measured[a], r.T_cam_base,
                              arm.T_cam_base_calibrated, *truth, tools[a].keypoints, m);
      }
      m.tracking_confidence = r.confidence;
      m.tracking_status = r.status;
      jf["tools"].push_back(
          {{"name", arm.name},
           {"status", tracking::toString(r.status)},
           {"confidence", optionalNumber(m.tracking_confidence)},
           {"tip_error_mm", optionalNumber(m.tracking_tip_error, 1e3)},
           {"kinematics_only_tip_error_mm", optionalNumber(m.kinematics_only_tip_error, 1e3)},
           {"reprojection_error_px", optionalNumber(m.reprojection_error)},
           {"handeye_error_mm", optionalNumber(m.handeye_error_translation, 1e3)},
           {"handeye_error_deg", optionalNumber(m.handeye_error_rotation, 180.0 / M_PI)},
           {"templates", r.templates},
           {"found", r.found},
           {"kept", r.kept},
           {"used", r.used},
           {"search_radius_px", r.search_radius_px},
           {"sigma_pixel_px", r.sigma_pixel_px},
           {"tip_sigma_mm",
            r.tip_sigma_m ? nlohmann::json(1e3 * *r.tip_sigma_m) : nlohmann::json()},
           {"acquisition_score",
            r.acquisition_score ? nlohmann::json(*r.acquisition_score) : nlohmann::json()},
           {"acquired", r.acquired},
           {"silhouette_score",
            r.silhouette ? nlohmann::json(r.silhouette->normalised) : nlohmann::json()},
           {"silhouette_px",
            r.silhouette ? nlohmann::json(r.silhouette->silhouette_px) : nlohmann::json()},
           {"silhouette_ignored_px",
            r.silhouette ? nlohmann::json(r.silhouette->ignored_px) : nlohmann::json()},
           {"window_solved", r.window_solved},
           {"problem", r.problemText()},
           {"keypoints", nlohmann::json::array()}});
      // Each keypoint's search, with where the truth puts it (pixels of its eye).
      for (const tracking::KeypointTrace& k : tracker.keypoints()) {
        if (k.tool != a) continue;
        const kinematics::ToolKeypoint* key = nullptr;
        for (const auto& c : tools[a].keypoints)
          if (c.name == k.name) key = &c;
        nlohmann::json jk = {{"name", k.name},
                             {"eye", k.eye == 0 ? "left" : "right"},
                             {"predicted_px", {k.predicted_px.x(), k.predicted_px.y()}},
                             {"detected_px", {k.detected_px.x(), k.detected_px.y()}},
                             {"score", k.score},
                             {"found", k.found},
                             {"kept", k.kept}};
        if (key != nullptr && truth) {
          const Pose T_eye_cam =
              k.eye == 0 ? Pose::Identity() : dataset.world.rig_calibrated.T_right_left;
          const auto uv = camera::project(
              k.eye == 0 ? dataset.world.rig_calibrated.left : dataset.world.rig_calibrated.right,
              T_eye_cam * (arm.T_cam_base_true * (truth->fk_true.link(key->link) * key->p_link)));
          if (uv) jk["true_px"] = {uv->x(), uv->y()};
        }
        jf["tools"].back()["keypoints"].push_back(std::move(jk));
      }
    }
    per_frame.push_back(std::move(jf));
    metrics.add(std::move(fm));
  }

  sim::RunInfo run;
  run.scenario = dataset.scenario;
  run.seed = dataset.seed;
  run.prediction_enabled = false;
  run.tracking_enabled = true;
  for (const sim::ArmSetup& arm : dataset.world.arms)
    run.tool_names.push_back(arm.name);
  const nlohmann::json summary = sim::metricsJson(metrics.summary(), run);
  nlohmann::json out;
  out["dataset"] = args.dataset;
  out["eyes"] = args.eyes;
  out["ground_truth"] = dataset.ground_truth;
  out["frames"] = tracked_frames;
  out["warmup_s"] = args.warmup_s;
  out["tracking"] = summary["tracking"];
  out["kinematics_only"] = summary["kinematics_only"];
  out["track_hz"] =
      track_s > 0.0 ? std::round(static_cast<double>(tracked_frames) / track_s * 10.0) / 10.0 : 0.0;
  out["per_frame"] = std::move(per_frame);
  const std::filesystem::path partial = out_path.string() + ".partial";
  {
    std::ofstream file(partial);
    file << out.dump(1) << '\n';
    if (!file) throw Error(fmt::format("--out: cannot write {}", partial.string()));
  }
  std::filesystem::rename(partial, out_path);
  if (metrics.summary().frames_summarised == 0) {
    fmt::print(stderr, "sarpd track: note: no frame after the {} s warm-up; the summary is empty\n",
               args.warmup_s);
  }
  const auto mean = [&](const char* group, const char* key) {
    const nlohmann::json& v = out[group][key];
    return v.is_null() ? std::string("n/a") : fmt::format("{:.2f}", v.get<double>());
  };
  fmt::print(
      "sarpd track: {} frames at {:.1f} Hz; from {} s: tip error {} mm (kinematics only {} "
      "mm), reprojection {} px, hand-eye {} mm / {} deg; wrote {}\n",
      tracked_frames, out["track_hz"].get<double>(), args.warmup_s,
      mean("tracking", "tip_error_mm_mean"), mean("kinematics_only", "tip_error_mm_mean"),
      mean("tracking", "reprojection_error_px_mean"), mean("tracking", "handeye_error_mm_mean"),
      mean("tracking", "handeye_error_deg_mean"), args.out);
}

struct BenchTrackArgs {
  std::string size = "720x576";
  int frames = 300;
  int distinct = 90;
  std::string eyes = "stereo";
  bool json = false;
};

/// Tracking rate on simulated peg-transfer frames at the requested size: `distinct` frames are
/// simulated first (not timed), then played forwards and backwards (so the motion stays
/// continuous) through the tracker for `frames` timed calls, after one pass to converge.
void benchTrack(const BenchTrackArgs& args) {
  if (args.frames < 1) throw Error(fmt::format("--frames: must be >= 1, got {}", args.frames));
  if (args.distinct < 2)
    throw Error(fmt::format("--distinct: must be >= 2, got {}", args.distinct));
  const tracking::TrackingEyes eyes = parseEyes(args.eyes, "--eyes");
  const cv::Size size = parseSize(args.size, "--size");
  sim::ScenarioOptions scenario;
  scenario.calibration = davinciCalibrationFile();
  scenario.image_width = size.width;
  scenario.image_height = size.height;
  const sim::FrameSequence sequence =
      sim::simulateFrames(scenario, static_cast<std::size_t>(args.distinct));
  const std::vector<kinematics::Psm> psms = sequence.world.psms();
  const std::vector<tracking::TrackerTool> tools = sim::trackerTools(sequence.world, psms);
  tracking::HandEyeTrackerOptions options;
  options.images.eyes = eyes;
  tracking::HandEyeTracker tracker(sequence.world.rig_calibrated, tools, options);
  const std::size_t n = sequence.frames.size();
  const auto frameAt = [&](std::size_t i) -> const sim::RobotFrame& {
    const std::size_t period = 2 * (n - 1);
    const std::size_t k = i % period;
    return sequence.frames[k < n ? k : period - k];
  };
  std::int64_t stamp = 0;
  const auto step = [&](std::size_t i) {
    const sim::RobotFrame& f = frameAt(i);
    std::vector<tracking::ToolObservation> observations;
    for (std::size_t a = 0; a < psms.size(); ++a)
      observations.push_back({psms[a].fk(f.q[a], f.jaw[a])});
    stamp += 33'333'333;  // the stamps keep increasing when the frames play backwards
    return tracker.track(stamp, f.left, f.right, observations);
  };
  for (std::size_t i = 0; i < n; ++i)
    (void)step(i);  // converge first: the rate of tracking, not of initialising, is measured
  double total_s = 0.0;
  double templates_s = 0.0;
  tracking::TrackTiming stages;
  std::size_t tracking_frames = 0;
  for (int i = 0; i < args.frames; ++i) {
    const std::vector<tracking::ToolTrackResult> r = step(n + static_cast<std::size_t>(i));
    const tracking::TrackTiming& timing = tracker.timing();
    total_s += timing.total_s;
    templates_s += timing.templates_s;
    stages.edges_s += timing.edges_s;
    stages.response_maps_s += timing.response_maps_s;
    stages.matching_s += timing.matching_s;
    for (const auto& t : r)
      if (t.status == tracking::TrackStatus::kTracking) ++tracking_frames;
  }
  nlohmann::json j;
  j["size"] = args.size;
  j["eyes"] = args.eyes;
  j["tools"] = psms.size();
  j["threads"] = cv::getNumThreads();
  j["frames"] = args.frames;
  j["track_hz"] = static_cast<double>(args.frames) / total_s;
  j["template_hz"] = static_cast<double>(args.frames) / templates_s;
  j["track_ms"] = 1e3 * total_s / args.frames;
  // CPU time a frame per stage, summed over tools and eyes (they run in parallel).
  j["stage_cpu_ms"] = {{"templates", 1e3 * templates_s / args.frames},
                       {"edges", 1e3 * stages.edges_s / args.frames},
                       {"response_maps", 1e3 * stages.response_maps_s / args.frames},
                       {"matching", 1e3 * stages.matching_s / args.frames}};
  j["tracking_share"] =
      static_cast<double>(tracking_frames) / static_cast<double>(args.frames * psms.size());
  if (args.json) {
    std::cout << j.dump() << '\n';
  } else {
    fmt::print(
        "sarpd bench track: {} tools at {} ({}), {} threads: tracking {:.1f} Hz ({:.2f} ms "
        "a frame), templates {:.1f} Hz; {:.0f} % of tool-frames tracked\n",
        psms.size(), args.size, args.eyes, cv::getNumThreads(), j["track_hz"].get<double>(),
        j["track_ms"].get<double>(), j["template_hz"].get<double>(),
        100.0 * j["tracking_share"].get<double>());
  }
}

}  // namespace

void addTrackingOptions(CLI::App& command, TrackingArgs& args) {
  command.add_flag("--no-tracking", args.no_tracking,
                   "no hand-eye correction: the console draws with the calibrated hand-eye");
  addTrackerSwitches(command, args.no_acquisition, args.no_window_solve);
  command
      .add_option("--tracking-eyes", args.eyes,
                  "stereo (keypoints in both images) or mono (the left image, as the paper)")
      ->capture_default_str();
  command.add_flag("--tissue-depth", args.tissue_depth,
                   "the console measures what lies in front of the predicted tools in the delayed "
                   "stereo pair and fades the tools behind it (docs/tissue.md)");
  command
      .add_option(
          "--view", args.view,
          "with a moving endoscope (--ecm scripted): predicted (the tools drawn from the "
          "camera the commands will produce, over the delayed images warped to it) or "
          "delayed (the paper's: drawn in the delayed image's camera; docs/moving-camera.md)")
      ->check(CLI::IsMember({"predicted", "delayed"}))
      ->capture_default_str();
}

void TrackingArgs::applyTo(sim::PipelineOptions& options) const {
  options.tracking = !no_tracking;
  options.tracking_eyes = parseTrackingEyes(eyes);
  options.tracking_acquisition = !no_acquisition;
  options.tracking_window_solve = !no_window_solve;
  options.tissue.enabled = tissue_depth;
  const std::optional<console::CameraView> camera_view = console::cameraViewFromName(view);
  if (!camera_view) throw Error(fmt::format("--view: '{}' is not one of predicted, delayed", view));
  options.view = *camera_view;
}

tracking::TrackingEyes parseTrackingEyes(const std::string& eyes) {
  return parseEyes(eyes, "--tracking-eyes");
}

void addTrackCommands(CLI::App& app) {
  {
    CLI::App* bench = app.get_subcommand("bench");  // made by addRenderCommands
    auto args = std::make_shared<BenchTrackArgs>();
    CLI::App* sub =
        bench->add_subcommand("track", "tracker rate on simulated peg-transfer frames (two tools)");
    sub->add_option("--size", args->size, "image size WIDTHxHEIGHT")->capture_default_str();
    sub->add_option("--frames", args->frames, "timed frames")->capture_default_str();
    sub->add_option("--distinct", args->distinct, "frames simulated and played back and forth")
        ->capture_default_str();
    sub->add_option("--eyes", args->eyes, "stereo or mono")->capture_default_str();
    sub->add_flag("--json", args->json, "print one JSON object on one line");
    sub->callback([args] { benchTrack(*args); });
  }
  auto args = std::make_shared<TrackArgs>();
  CLI::App* sub = app.add_subcommand(
      "track",
      "track the tools of a recorded dataset offline (the hand-eye correction), evaluated "
      "against its ground truth");
  sub->add_option("dataset", args->dataset, "dataset folder (docs/datasets.md)")->required();
  sub->add_option("--out", args->out, "JSON file to write: summary and per-frame results")
      ->required();
  sub->add_option("--eyes", args->eyes,
                  "stereo (keypoints in both images) or mono (the left image only)")
      ->capture_default_str();
  addHandEyeOption(*sub, args->handeye_files);
  sub->add_flag("--pnp", args->pnp,
                "start with PnP over a few frames (default: the EKF from the calibration)");
  addTrackerSwitches(*sub, args->no_acquisition, args->no_window_solve);
  sub->add_option("--warmup", args->warmup_s, "seconds left out of the summary at the start")
      ->capture_default_str();
  sub->add_option("--max-frames", args->max_frames, "track at most this many frames (0: all)");
  sub->callback([args] { runTrack(*args); });
}

}  // namespace sarpd::apps

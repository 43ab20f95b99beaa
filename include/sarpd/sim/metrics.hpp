#pragma once

// The demo's per-frame measurements and their summary (docs/metrics.md), as plain data: the
// simulator fills one FrameMetrics per displayed frame; MetricsAccumulator keeps them and computes
// mean, median, p95, min and max per quantity; metricsJson() turns the summary into metrics.json.
// Nothing here knows the simulator: the same code serves `sarpd demo` and `sarpd replay`.
//
// Every measurement is optional: a quantity that was not measured in a frame (tracking off, the
// tool out of view in both silhouettes, no prediction yet during the first delay) is nullopt, and
// a quantity never measured in the whole run is JSON null, never NaN. Units are SI (metres,
// seconds, radians); metricsJson converts to mm, ms and degrees and says so in the key names.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <sarpd/teleop/clock.hpp>
#include <sarpd/tracking/track_status.hpp>

namespace sarpd::sim {

using teleop::TimeNs;

/// One tool in one displayed frame.
struct ToolFrameMetrics {
  /// IoU of the predicted silhouette drawn at master time t with the true silhouette the camera
  /// shows once those commands have executed (maskIoU; nullopt when both are empty).
  std::optional<double> prediction_iou;
  /// |predicted tip - true tip at execution|, m.
  std::optional<double> prediction_tip_error;
  /// |predicted tip - tip at the joints the robot measured at execution|, both in the base frame
  /// through the console's kinematics, m: the predictor's own error, without the hand-eye's or
  /// the kinematics' (no truth needed: real recordings have it too).
  std::optional<double> prediction_joint_tip_error;
  /// |tip from the corrected (tracked) kinematics - true tip|, m; nullopt when tracking is off.
  std::optional<double> tracking_tip_error;
  /// |tip from kinematics with the calibrated hand-eye only - true tip|, m.
  std::optional<double> kinematics_only_tip_error;
  /// Mean reprojection error of the tool's keypoints under the corrected kinematics, px.
  std::optional<double> reprojection_error;
  /// Opacity of the predicted overlay, [0, 1] (eq. 7-8).
  std::optional<double> opacity;
  /// The tracker's hand-eye of this tool's arm (what the display drew with) vs the true one:
  /// translation (m) and rotation angle (rad); nullopt when tracking is off.
  std::optional<double> handeye_error_translation;
  std::optional<double> handeye_error_rotation;
  /// The tracker's confidence in [0, 1] and status.
  std::optional<double> tracking_confidence;
  std::optional<tracking::TrackStatus> tracking_status;
  /// Simulator ground truth: a flap of tissue hides the tool (sim/occlusion.hpp).
  std::optional<bool> occluded;
  /// Tissue in front of the tool (issue 31, docs/tissue.md). The share of the true tool's
  /// silhouette that the scene's tissue (a fold over the board) hides once the commands behind
  /// the prediction have executed; nullopt when not scored (no truth, the tool out of view, or
  /// a flap, which the scorer does not draw).
  std::optional<double> tissue_cover_true;
  /// The share the console judged behind tissue (console::ToolShown::behind_tissue_share).
  std::optional<double> tissue_cover_judged;
  /// IoU of what the console drew as the tool's visible part (its predicted silhouette less
  /// what it judged behind tissue) with the true visible silhouette; nullopt when the console
  /// judged nothing.
  std::optional<double> visible_iou;
  /// The HUD marked this tool's overlay uncertain: the video is stale, the tracker is not
  /// tracking, or the frame's joints put the tip off where the prediction said
  /// (console::Uncertainty).
  bool uncertain = false;
};

/// One displayed frame.
struct FrameMetrics {
  TimeNs t = 0;   ///< master-side time of the displayed frame
  int frame = 0;  ///< frame index
  /// Robot-side time the shown frame was taken: with t, how old the video on screen is.
  TimeNs frame_stamp = 0;
  std::vector<ToolFrameMetrics> tools;  ///< one entry per tool, in RunInfo::tool_names order
  /// Display rate: 1 / (time since the previous displayed frame) on the pipeline's clock, so it
  /// is deterministic in lock-step (the simulated clock) and the real rate in real time. nullopt
  /// for the first frame. metrics.json's render.fps.
  std::optional<double> display_fps;
  // Wall-clock measurements (timing.json): they depend on the machine, never on the seed alone.
  std::optional<double> render_fps;       ///< stereo AR renderer throughput, 1 / render_time
  std::optional<double> render_time;      ///< uploading the images and drawing both eyes, s
  std::optional<double> passthrough_fps;  ///< passthrough display of the same frames
  std::optional<double> display_latency;  ///< a frame's arrival to its display, s
  /// The frame was shown before: no good new one had arrived when the display's period was up
  /// (the display keeps its rate, issue 10).
  bool repeated = false;
  /// The video was older than d/2 + ConsoleOptions::stale_after_s: the HUD marked it stale.
  bool stale = false;
  /// A moving endoscope (issue 31): how far the camera the commands will produce is from the
  /// shown frame's (the console's DisplayRecord::camera), and whether that is a moving camera
  /// (beyond kCameraMovingM or kCameraMovingRad); the share of the predicted view the delayed
  /// cameras did not see, and the warp's time (wall clock), when it was warped. nullopt with a
  /// fixed camera.
  std::optional<double> camera_ahead_m;
  std::optional<double> camera_ahead_rad;
  bool camera_moving = false;
  std::optional<double> view_no_data_share;
  std::optional<double> warp_time;
};

/// A display is "while the camera moves" when the camera the commands will produce is this far
/// from the shown frame's (the delayed image is then not the view the commands will give).
inline constexpr double kCameraMovingM = 0.0005;
inline constexpr double kCameraMovingRad = 0.25 * 3.14159265358979 / 180.0;

/// How hard the run's world was (metrics.json's world.*, issue 29): what the console was up
/// against, measured on the robot's frames and their truth. nullopt: not measured (no setpoints
/// sent, no ground truth).
/// The realistic world's drawn look, as metrics.json's world.look reports it (sim/world_look.hpp
/// draws it).
struct LookInfo {
  std::string background;  ///< "tissue" or "bench"
  double bench_grey = 0.0;
  double light_temperature_k = 0.0;
  double light_intensity = 0.0;  ///< times the nominal light's
  double haze_density = 0.0;
  double blur_sigma_px = 0.0;
  double noise_sigma = 0.0;  ///< grey levels
  int jpeg_quality = 0;      ///< 0: none
  bool auto_exposure = false;
  double exposure_s = 0.0;  ///< the motion blur's exposure; 0: none (metrics.json: exposure_ms)
};

struct WorldInfo {
  std::string name;  ///< "nominal", "realistic", or "recorded" (a real robot's dataset)
  std::uint64_t seed = 0;
  /// The shift (s) that best aligns the measured joints to the setpoints the robot sent.
  std::optional<double> slave_lag;
  /// RMS of setpoint - measured over the frames: revolute joints (rad), the insertion (m).
  std::optional<double> joint_tracking_error_rms;
  std::optional<double> insertion_tracking_error_rms;
  /// RMS over frames and tools of |true tip - tip of the nominal kinematics at the measured
  /// joints|, both through the TRUE hand-eye: the error the robot's kinematics alone cause (m).
  std::optional<double> kinematic_tip_error_rms;
  /// The camera's deviation from its calibration: the mean reprojection shift (px) at the tools'
  /// mean depth (sim/lens_errors.hpp).
  std::optional<double> lens_reprojection_shift_px;
  /// The realistic world's drawn look (none: the nominal look, or a recording).
  std::optional<LookInfo> look;
  /// How the tools were drawn: "console" (the console's model) or "dvrk" (dVRK's meshes); none
  /// for a recording without ground truth.
  std::optional<std::string> instruments;
};

/// What a run was: the settings metrics.json and report.md repeat so that a file says what it
/// measured.
/// The dynamic predictor's fit for one tool (metrics.json's prediction.dynamic.per_tool).
struct PredictorToolInfo {
  /// The share of displayed frames whose prediction was the dynamic model's (the rest: the
  /// setpoint's, while the fit was not usable).
  double dynamic_share = 0.0;
  std::size_t joints_usable = 0;  ///< at the end of the run
  std::size_t updates = 0;        ///< the fewest samples a joint learnt from
  std::optional<double> lag_ms;   ///< the model's lag behind the setpoint, at the end
};

/// The video a run wrote (sarpd demo's demo.mp4), as metrics.json's "video" and the report give it.
struct VideoFileInfo {
  std::string file;   ///< its name in the output folder
  std::string codec;  ///< ffprobe's name: "h264", or a fallback's ("mpeg4", "mjpeg")
};

struct RunInfo {
  std::string scenario;
  std::uint64_t seed = 0;
  double delay_s = 0.0;
  bool prediction_enabled = true;
  bool tracking_enabled = true;
  std::vector<std::string> tool_names;  ///< e.g. {"PSM1", "PSM2"}; missing ones are "tool<i>"
  std::optional<WorldInfo> world;       ///< metrics.json's "world", when measured
  std::string predictor = "setpoint";   ///< --predictor
  /// Per tool, with the dynamic predictor (empty otherwise).
  std::vector<PredictorToolInfo> predictor_fit;
  /// With the console's tissue depth on: how many displays ended in each of its statuses, by
  /// the status's text (console::TissueDepthStatus: "measured", "no valid depth", ...), in the
  /// enum's order; empty when it was off. metrics.json's occlusion.depth_status.
  std::vector<std::pair<std::string, std::size_t>> tissue_depth_displays;
  /// A moving endoscope: "fixed" or "scripted" (--ecm), the view (--view), and how many
  /// displays ended in each status of the frame's camera and of the view
  /// (console::FrameCameraStatus, console::ViewStatus texts); empty for a fixed camera.
  std::string ecm = "fixed";
  std::string view = "predicted";
  std::vector<std::pair<std::string, std::size_t>> frame_camera_displays;
  std::vector<std::pair<std::string, std::size_t>> view_displays;
  /// The predicted camera's response model (--predictor dynamic with a moving endoscope):
  /// dynamic_share over the displays with a predicted camera; nullopt otherwise.
  std::optional<PredictorToolInfo> camera_predictor_fit;
  std::optional<VideoFileInfo> video;  ///< when the run wrote one
};

/// Statistics of one quantity over the summarised frames (all tools pooled, or one tool).
/// Percentiles interpolate linearly between the closest ranks of the sorted samples x_0..x_{n-1}:
/// p(q) = x_i + f (x_{i+1} - x_i) with i + f = q (n - 1) (numpy's default); median = p(0.5).
struct Statistics {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double min = 0.0;
  double max = 0.0;
};

/// Statistics of `samples`; nullopt when there are none. Throws sarpd::Error on a non-finite value
/// (the accumulator never passes one).
[[nodiscard]] std::optional<Statistics> computeStatistics(std::vector<double> samples);

/// One quantity, pooled over tools and per tool (per_tool[i] for tool i).
struct QuantitySummary {
  std::optional<Statistics> all;
  std::vector<std::optional<Statistics>> per_tool;
  /// Samples that were present but not finite (NaN, inf): left out of the statistics and counted
  /// here, so a broken measurement is visible instead of silently dropped.
  std::size_t non_finite = 0;
};

/// One stretch of frames in which a tool was hidden (ToolFrameMetrics::occluded), and how the
/// tracker took it: the time from the first hidden frame to its first "lost" status while
/// hidden, and from the first frame it showed again to its first "tracking" status (nullopt:
/// never, or the run ended first).
struct OcclusionSummary {
  std::size_t tool = 0;
  TimeNs start = 0;           ///< first hidden frame
  std::optional<TimeNs> end;  ///< first frame visible again
  std::optional<double> lost_after_s;
  std::optional<double> reacquired_after_s;
};

struct MetricsSummary {
  std::size_t frames = 0;             ///< frames added in total
  std::size_t frames_summarised = 0;  ///< frames at or after summary_from
  std::size_t tools = 0;              ///< largest tool count of any frame
  TimeNs first_t = 0;                 ///< earliest frame time (0 when there are no frames)
  TimeNs last_t = 0;                  ///< latest frame time
  TimeNs summary_from = 0;            ///< first_t + warmup
  QuantitySummary prediction_iou;
  QuantitySummary prediction_tip_error;        ///< m
  QuantitySummary prediction_joint_tip_error;  ///< m
  QuantitySummary tracking_tip_error;          ///< m
  QuantitySummary kinematics_only_tip_error;   ///< m
  QuantitySummary reprojection_error;          ///< px
  QuantitySummary opacity;
  QuantitySummary display_fps;  ///< per-frame quantities have no per_tool entries
  QuantitySummary render_fps;
  QuantitySummary render_time;  ///< s
  QuantitySummary passthrough_fps;
  QuantitySummary display_latency;            ///< s
  QuantitySummary handeye_error_translation;  ///< m
  QuantitySummary handeye_error_rotation;     ///< rad
  QuantitySummary tracking_confidence;
  /// Per tool (pooled in `all`): the share of summarised frames in which the tracker's status
  /// was "tracking"; empty when tracking is off.
  std::optional<double> tracking_share;
  /// Status honesty: of the summarised tool-frames labelled "tracking" whose tip error is
  /// known, the share whose tracked tip is more than kWrongLockTipError from the truth (a wrong
  /// lock shown as tracking). Empty when none is labelled "tracking".
  std::optional<double> wrong_lock_share;
  std::size_t tracking_frames_scored = 0;  ///< the tool-frames wrong_lock_share is over
  /// Every occlusion of the run, warm-up included, in the order they started.
  std::vector<OcclusionSummary> occlusions;
  /// Tissue in front of the prediction (issue 31), over the summarised tool-frames whose
  /// predicted tool the tissue truly covers by at least kCoveredShare: the console's visible-part
  /// IoU, and the prediction IoU of the same frames (the tool drawn on top of the tissue).
  QuantitySummary visible_iou_covered;
  QuantitySummary on_top_iou_covered;
  std::size_t covered_tool_frames = 0;
  /// Over the tool-frames with both: the true and judged shares and |judged - true|.
  QuantitySummary tissue_cover_true;
  QuantitySummary tissue_cover_judged;
  QuantitySummary tissue_cover_error;
  /// Of the covered tool-frames with a judgement, the share judged below kSaidBehindShare (the
  /// HUD did not say "behind tissue"); of those truly uncovered (below kUncoveredShare), the
  /// share judged at or above it (it said so wrongly). Empty when there are none.
  std::optional<double> tissue_missed_share;
  std::optional<double> tissue_false_share;
  /// A moving endoscope (issue 31), over the summarised frames while the camera moves
  /// (FrameMetrics::camera_moving): the prediction IoU and the tracking tip error there, how
  /// many frames, how far ahead the camera was, and the warp's no-data share and time.
  std::size_t camera_moving_frames = 0;
  QuantitySummary prediction_iou_moving;
  QuantitySummary tracking_tip_error_moving;  ///< m
  QuantitySummary camera_ahead;               ///< m, per frame
  QuantitySummary camera_ahead_rotation;      ///< rad, per frame
  QuantitySummary view_no_data_share;         ///< per frame
  QuantitySummary warp_time;                  ///< s, per frame (timing.json)
};

/// A predicted tool truly behind tissue by this share of its silhouette is "covered" (issue 31's
/// acceptance: at least 30 %).
inline constexpr double kCoveredShare = 0.3;
/// The console's HUD says "behind tissue" from this judged share
/// (console::TissueOcclusionOptions::behind_tissue_share's default).
inline constexpr double kSaidBehindShare = 0.1;
/// Below this true share a tool is not behind tissue.
inline constexpr double kUncoveredShare = 0.05;

/// A tracked tip further than this from the truth is a wrong lock (issue 29's honesty bound).
inline constexpr double kWrongLockTipError = 3e-3;  // m

struct MetricsOptions {
  /// Frames earlier than this many seconds after the first frame are kept (and plotted) but left
  /// out of the summary, e.g. 1 s to skip the start-up before the first delayed frame arrives.
  double warmup_s = 0.0;

  /// Throws sarpd::Error naming MetricsOptions.warmup_s unless it is finite and >= 0.
  void validate() const;
};

/// Collects the frames of a run and summarises them.
class MetricsAccumulator {
 public:
  /// Validates the options (throws sarpd::Error).
  explicit MetricsAccumulator(MetricsOptions options = {});

  /// Adds one frame. Frames may come in any order; the summary does not depend on it.
  void add(FrameMetrics frame);

  [[nodiscard]] const std::vector<FrameMetrics>& frames() const { return frames_; }
  [[nodiscard]] const MetricsOptions& options() const { return options_; }

  [[nodiscard]] MetricsSummary summary() const;

 private:
  MetricsOptions options_;
  std::vector<FrameMetrics> frames_;
};

/// metrics.json's content. Keys are sorted (nlohmann::json objects are ordered maps) and every
/// number is rounded to 6 decimals in the key's unit, so the same input gives the same text byte
/// for byte. Nothing measured on the wall clock goes in here (see timingJson): in lock-step the
/// same seed gives the same file. Keys are listed in docs/metrics.md.
[[nodiscard]] nlohmann::json metricsJson(const MetricsSummary& summary, const RunInfo& run);

/// metrics.json's "including_warmup": every pooled mean of prediction, tracking and
/// kinematics_only (and the tracking and wrong-lock shares) of `all`, a summary of every frame
/// (warm-up 0), beside the main figures that leave the warm-up out.
[[nodiscard]] nlohmann::json includingWarmupJson(const MetricsSummary& all, const RunInfo& run);

/// How a run went on the machine, for timing.json.
struct TimingInfo {
  std::string mode = "lockstep";  ///< "lockstep" or "realtime"
  double wall_s = 0.0;            ///< wall-clock duration of the run
  double simulated_s = 0.0;       ///< pipeline-clock duration (console time) of the run
};

/// timing.json's content: the wall-clock measurements of a run (renderer throughput and time per
/// frame, passthrough rate, display latency, wall_s), which differ from machine to machine and
/// run to run. Same rounding and key order as metricsJson. Keys in docs/metrics.md.
[[nodiscard]] nlohmann::json timingJson(const MetricsSummary& summary, const RunInfo& run,
                                        const TimingInfo& timing);

}  // namespace sarpd::sim

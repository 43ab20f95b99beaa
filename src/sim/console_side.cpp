#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/console_side.hpp>
#include <sarpd/sim/silhouette.hpp>
#include <sarpd/sim/tool_overlay.hpp>
#include <sarpd/sim/tracking_evaluation.hpp>

namespace sarpd::sim {

namespace {

/// The video image: the AR view on top, the delayed images without prediction at half size below.
cv::Mat composeVideoFrame(const cv::Mat& ar_side_by_side, const cv::Mat& left,
                          const cv::Mat& right) {
  const int w = ar_side_by_side.cols;
  const int h = ar_side_by_side.rows;
  cv::Mat out(h + h / 2, w, CV_8UC3, cv::Scalar(0, 0, 0));
  ar_side_by_side.copyTo(out(cv::Rect(0, 0, w, h)));
  cv::Mat plain;
  cv::hconcat(left, right, plain);
  cv::Mat half;
  cv::resize(plain, half, cv::Size(w / 2, h / 2), 0.0, 0.0, cv::INTER_AREA);
  half.copyTo(out(cv::Rect(0, h, half.cols, half.rows)));
  const cv::Scalar white(255, 255, 255);
  cv::putText(out, "predictive display (stereo, left | right)", cv::Point(10, h - 12),
              cv::FONT_HERSHEY_SIMPLEX, 0.6, white, 1, cv::LINE_AA);
  cv::putText(out, "same moment without prediction", cv::Point(w / 2 + 20, h + 30),
              cv::FONT_HERSHEY_SIMPLEX, 0.7, white, 1, cv::LINE_AA);
  cv::putText(out, "(delayed images only)", cv::Point(w / 2 + 20, h + 60), cv::FONT_HERSHEY_SIMPLEX,
              0.6, white, 1, cv::LINE_AA);
  return out;
}

/// The silhouette renderer: the endoscope's geometry without its noise, blur or vignetting (the
/// masks come from the tool ids, which those effects never touch; a small texture is faster).
EndoscopeLookOptions maskLook() {
  EndoscopeLookOptions look;
  look.blur_sigma_px = 0.0;
  look.noise_sigma = 0.0;
  look.vignetting = 0.0;
  look.tissue_texture_px = 16;
  look.tissue_veins = 0;
  return look;
}

ConsoleSideOptions validated(ConsoleSideOptions options) {
  options.validate();
  return options;
}

bool finiteTarget(const teleop::SlaveTarget& target) {
  return std::isfinite(target.jaw) && target.T_base_tip.matrix().allFinite();
}

/// How long ago an alert's cause last happened is under the hold time.
bool recent(const std::optional<TimeNs>& when, TimeNs now, double hold_s) {
  return when && teleop::nsToSeconds(now - *when) < hold_s;
}

}  // namespace

void ConsoleSideOptions::validate() const {
  if (!std::isfinite(delay_s) || delay_s < 0.0)
    throw Error::inOptions("ConsoleSideOptions", "delay_s",
                           fmt::format("must be finite and >= 0, got {}", delay_s));
  opacity.validate();
  frame_check.validate();
  const auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0.0)
      throw Error::inOptions("ConsoleSideOptions", field,
                             fmt::format("must be finite and > 0, got {}", v));
  };
  positive(stale_after_s, "stale_after_s");
  positive(follow_tolerance_m, "follow_tolerance_m");
  positive(alert_hold_s, "alert_hold_s");
}

void ConsoleSide::setDelay(double delay_s) {
  ConsoleSideOptions changed = options_;
  changed.delay_s = delay_s;
  changed.validate();
  options_ = changed;
  half_delay_ = teleop::secondsToNs(0.5 * delay_s);
}

void ConsoleSide::setOpacity(const teleop::OpacityOptions& opacity) {
  opacity.validate();
  options_.opacity = opacity;
}

ConsoleSide::ConsoleSide(const WorldSetup& world, std::unique_ptr<CommandSource> commands,
                         ConsoleSideOptions options)
    : world_(world),
      commands_(std::move(commands)),
      options_(validated(options)),
      half_delay_(teleop::secondsToNs(0.5 * options.delay_s)),
      psms_(world.psms()),
      display_(world.rig),
      // The left eye alone: the prediction IoU compares left silhouettes.
      mask_camera_(world.rig.left, toolMeshes(psms_), world.scene_meshes, maskLook()) {
  if (!commands_) throw Error("ConsoleSide: no command source");
  for (std::size_t a = 0; a < world_.arms.size(); ++a) {
    predictors_.emplace_back(psms_[a], teleop::PredictorOptions{}, world_.arms[a].q0,
                             world_.arms[a].jaw0);
    display_.addTool(render::buildToolMeshes(psms_[a].tool().geometry));
    keypoints_.push_back(tracking::trackerKeypoints(psms_[a].tool().geometry));
    // Until a good command comes, "hold" is the pose the arm starts in.
    const teleop::Prediction& start = predictors_.back().current();
    last_good_targets_.push_back({.stamp = 0, .T_base_tip = start.T_base_tip, .jaw = start.jaw});
  }
  off_prediction_m_.assign(world_.arms.size(), 0.0);
  if (options_.tracking) {
    std::vector<tracking::TrackerTool> tools = trackerTools(world_, psms_);
    tracking::HandEyeTrackerOptions tracker_options;
    tracker_options.eyes = options_.tracking_eyes;
    tracker_options.acquisition = options_.tracking_acquisition;
    tracker_options.window_solve = options_.tracking_window_solve;
    // On its own thread on the wall clock, a search's time is frames the keypoints miss: at most
    // a quarter of the tracker's time (the 2-core machine's search at 360 px takes 20-150 ms).
    if (options_.asynchronous_tracking) tracker_options.acquisition_max_share = 0.25;
    tracker_ = std::make_unique<TrackerRunner>(
        tracking::HandEyeTracker(world_.rig, std::move(tools), tracker_options),
        options_.asynchronous_tracking ? TrackerRunner::Mode::kAsynchronous
                                       : TrackerRunner::Mode::kSynchronous);
  }
}

ConsoleSide::~ConsoleSide() = default;

void ConsoleSide::finishTracking() {
  if (tracker_) tracker_->drain();
}

std::vector<std::string> ConsoleSide::toolNames() const {
  std::vector<std::string> names;
  for (const ArmSetup& arm : world_.arms)
    names.push_back(arm.name);
  return names;
}

ConsoleCommand ConsoleSide::sample(TimeNs t) {
  ConsoleCommand command = commands_->at(t);
  if (command.targets.size() != predictors_.size())
    throw Error(fmt::format("console: the command source gave {} targets for {} arms",
                            command.targets.size(), predictors_.size()));
  bool refused = false;
  std::vector<Vec3> tips;
  tips.reserve(predictors_.size());
  for (std::size_t a = 0; a < predictors_.size(); ++a) {
    teleop::SlaveTarget& target = command.targets[a];
    if (finiteTarget(target)) {
      last_good_targets_[a] = target;
    } else {
      // The stamp stays the new one: the robot takes it as this sample's command, to hold.
      const TimeNs stamp = target.stamp;
      target = last_good_targets_[a];
      target.stamp = stamp;
      refused = true;
    }
    tips.push_back(predictors_[a].update(target).T_base_tip.translation());
  }
  if (refused) {
    ++rejections_.master_commands;
    last_master_rejection_ = t;
  }
  predicted_tips_.emplace_back(t, std::move(tips));
  // A frame compares with the prediction of d/2 before it; keep that and a few seconds more in
  // case frames stop coming (receive() trims the rest).
  const TimeNs keep = 2 * half_delay_ + teleop::secondsToNs(5.0);
  while (predicted_tips_.size() > 1 && predicted_tips_.front().first < t - keep)
    predicted_tips_.pop_front();
  return command;
}

FrameRejection ConsoleSide::receive(const RobotFrame& frame, TimeNs t) {
  const std::size_t arms = predictors_.size();
  const FrameRejection verdict =
      checkFrame(frame, shown_ ? &*shown_ : nullptr, arms,
                 cv::Size(world_.rig.left.width, world_.rig.left.height), options_.frame_check);
  if (verdict != FrameRejection::kNone) {
    ++rejections_.frames[static_cast<std::size_t>(verdict)];
    last_frame_rejection_ = std::pair{t, verdict};
    return verdict;
  }
  // The joints were measured after the commands sent d/2 before the frame had executed: the
  // prediction of that master sample said where the tip would be. The 1 us slack absorbs the
  // rounding of frame times to whole nanoseconds.
  const TimeNs predicted_at = frame.stamp - half_delay_ + 1000;
  auto after = std::upper_bound(
      predicted_tips_.begin(), predicted_tips_.end(), predicted_at,
      [](TimeNs value, const std::pair<TimeNs, std::vector<Vec3>>& e) { return value < e.first; });
  off_prediction_m_.assign(arms, 0.0);
  if (after != predicted_tips_.begin()) {
    const std::vector<Vec3>& predicted = std::prev(after)->second;
    for (std::size_t a = 0; a < arms; ++a)
      off_prediction_m_[a] = (psms_[a].tipPose(frame.q[a]).translation() - predicted[a]).norm();
    predicted_tips_.erase(predicted_tips_.begin(), std::prev(after));
  }
  shown_ = frame;
  shown_displayed_ = false;
  return FrameRejection::kNone;
}

void ConsoleSide::score(const RobotFrame& frame) {
  const std::size_t arms = predictors_.size();
  // Predictions displayed d/2 before this frame was taken: their commands have executed in it.
  // The 1 us slack absorbs the rounding of frame times to whole nanoseconds.
  const auto last = pending_.upper_bound(frame.stamp + 1000);
  const FrameTruth& truth = frame.truth;
  if (truth.tool_masks_left.empty() && truth.p_tip_cam.empty() && truth.scene.tools.empty()) {
    // A real robot's frame (a dataset without ground truth): nothing to score against.
    pending_.erase(pending_.begin(), last);
    return;
  }
  if (truth.tool_masks_left.size() != arms || truth.p_tip_cam.size() != arms ||
      truth.scene.tools.size() != arms)
    throw Error(fmt::format("console: frame {} has ground truth for {}, {} and {} arms, not {}",
                            frame.index, truth.tool_masks_left.size(), truth.p_tip_cam.size(),
                            truth.scene.tools.size(), arms));
  for (auto it = pending_.begin(); it != last; ++it) {
    SceneState predicted = frame.truth.scene;  // the rings as they are now: occlusions agree
    for (std::size_t a = 0; a < arms; ++a) {
      predicted.tools[a].fk = it->second.fk[a];
      predicted.tools[a].T_cam_base = it->second.T_cam_base[a];
    }
    const SimFrame masks = mask_camera_.render(predicted, EndoscopeOutputs::kSilhouettes);
    FrameMetrics& fm = frames_[it->second.frame];
    for (std::size_t a = 0; a < arms; ++a) {
      fm.tools[a].prediction_iou =
          maskIoU(masks.tool_masks_left[a], frame.truth.tool_masks_left[a]);
      const Vec3 p_pred_cam =
          it->second.T_cam_base[a] * it->second.fk[a].T_base_tip().translation();
      fm.tools[a].prediction_tip_error = (p_pred_cam - frame.truth.p_tip_cam[a]).norm();
    }
  }
  pending_.erase(pending_.begin(), last);
}

ConsoleSide::Displayed ConsoleSide::display(TimeNs t) {
  if (!shown_) throw Error("console: display() before any good frame arrived");
  const RobotFrame& frame = *shown_;
  const bool fresh = !shown_displayed_;
  shown_displayed_ = true;
  const std::size_t arms = predictors_.size();
  FrameMetrics fm;
  fm.t = t;
  fm.frame = static_cast<int>(frame.index);
  fm.frame_stamp = frame.stamp;
  fm.tools.resize(arms);
  fm.repeated = !fresh;
  // How late the video is beyond the link's d/2.
  const double late_s = teleop::nsToSeconds(t - frame.stamp - half_delay_);
  fm.stale = late_s > options_.stale_after_s;
  // The display rate on the pipeline's clock (simulated in lock-step, wall in real time).
  if (last_display_ && t > *last_display_)
    fm.display_fps = 1e9 / static_cast<double>(t - *last_display_);
  last_display_ = t;
  if (fm.display_fps)
    hud_fps_ = hud_fps_ == 0.0 ? *fm.display_fps : 0.9 * hud_fps_ + 0.1 * *fm.display_fps;

  // The tracker gets the frame (with the joints that came with it); the display draws with the
  // newest hand-eye it has.
  std::optional<TrackerSnapshot> tracked;
  std::vector<kinematics::PsmFk> fk_measured;
  if (tracking()) {
    TrackerFrame job{frame.stamp, frame.left, frame.right, {}};
    for (std::size_t a = 0; a < arms; ++a) {
      fk_measured.push_back(psms_[a].fk(frame.q[a], frame.jaw[a]));
      job.tools.push_back({fk_measured.back()});
    }
    if (fresh) tracker_->submit(std::move(job));  // a frame shown again has nothing new
    tracked = tracker_->latest();
  }
  std::vector<render::ToolFrameInput> inputs(arms);
  render::HudInfo hud{.delay_s = options_.delay_s, .fps = hud_fps_, .tools = {}, .alerts = {}};
  if (fm.stale) hud.alerts.push_back(fmt::format("VIDEO STALE: {:.1f} s late", late_s));
  if (last_frame_rejection_ && recent(last_frame_rejection_->first, t, options_.alert_hold_s))
    hud.alerts.push_back(
        fmt::format("FRAME REJECTED: {}", toString(last_frame_rejection_->second)));
  if (recent(last_master_rejection_, t, options_.alert_hold_s))
    hud.alerts.emplace_back("MASTER INPUT REJECTED: last command held");
  Pending wait{.frame = frames_.size(), .fk = {}, .T_cam_base = {}};
  std::vector<Pose> tips_shown;
  tips_shown.reserve(arms);  // references into it are held within each iteration only
  for (std::size_t a = 0; a < arms; ++a) {
    const ArmSetup& arm = world_.arms[a];
    const Pose& T_base_tip_shown = tips_shown.emplace_back(psms_[a].tipPose(frame.q[a]));
    // Kinematics only: where the calibrated hand-eye and the measured joints put the tip,
    // against where it is (the true hand-eye and the true joints, wrist offsets included).
    if (a < frame.truth.p_tip_cam.size())
      fm.tools[a].kinematics_only_tip_error =
          (arm.T_cam_base_calibrated * T_base_tip_shown.translation() - frame.truth.p_tip_cam[a])
              .norm();
    const OverlayHandEye handeye =
        overlayHandEye(arm.T_cam_base_calibrated, tracked ? &*tracked : nullptr, a);
    if (tracked) {
      const tracking::ToolTrackResult& r = tracked->results[a];
      // The corrected kinematics of this frame's joints against its truth.
      if (frame.truth.q.size() == arms && frame.truth.jaw.size() == arms) {
        const TrackingTruth truth{psms_[a].fk(frame.truth.q[a], frame.truth.jaw[a]),
                                  arm.T_cam_base_true};
        evaluateTracking(world_.rig.left, fk_measured[a], handeye.T_cam_base,
                         arm.T_cam_base_calibrated, truth, keypoints_[a], fm.tools[a]);
      }
      fm.tools[a].tracking_confidence = r.confidence;
      fm.tools[a].tracking_status = std::string(tracking::toString(r.status));
    }
    if (a < frame.truth.occluded.size()) fm.tools[a].occluded = frame.truth.occluded[a];
    const ToolOverlay overlay =
        toolOverlay(psms_[a], predictors_[a].current(), T_base_tip_shown, handeye.T_cam_base, a,
                    options_.prediction, options_.opacity);
    inputs[a] = overlay.input;
    wait.T_cam_base.push_back(handeye.T_cam_base);
    wait.fk.push_back(inputs[a].fk);
    if (options_.prediction) fm.tools[a].opacity = overlay.opacity;
    std::string uncertain;
    if (fm.stale) {
      uncertain = "video stale";
    } else if (tracked && !tracked->error.empty()) {
      uncertain = "tracker failed";
    } else if (tracked && tracked->results[a].status != tracking::TrackStatus::kTracking) {
      uncertain = std::string(tracking::toString(tracked->results[a].status));
    } else if (off_prediction_m_[a] > options_.follow_tolerance_m) {
      uncertain = fmt::format("robot {:.0f} mm off prediction", off_prediction_m_[a] * 1e3);
    }
    fm.tools[a].uncertain = !uncertain.empty();
    hud.tools.push_back({.name = arm.name,
                         .tracking = handeye.source,
                         .alpha = options_.prediction ? inputs[a].alpha : 0.0F,
                         .uncertain = std::move(uncertain)});
  }
  const auto render_start = std::chrono::steady_clock::now();
  display_.setImages(frame.left, frame.right);
  display_.setHud(render::renderHud(render::hudLines(hud)));
  (void)display_.render(inputs);
  render::StereoArRenderer::finish();
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
  fm.render_time = render_s;
  if (render_s > 0.0) fm.render_fps = 1.0 / render_s;
  cv::Mat video;
  if (options_.compose_video)
    video = composeVideoFrame(display_.readLayout(render::OutputLayout::kSideBySide), frame.left,
                              frame.right);
  if (options_.prediction && options_.score_predictions)
    pending_.emplace(t + half_delay_, std::move(wait));
  frames_.push_back(std::move(fm));
  return {frames_.back(), std::move(video), std::move(tips_shown)};
}

}  // namespace sarpd::sim

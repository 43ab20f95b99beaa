#include <algorithm>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/run_scorer.hpp>
#include <sarpd/sim/silhouette.hpp>
#include <sarpd/sim/tracking_evaluation.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::sim {

namespace {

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

}  // namespace

RunScorer::RunScorer(const WorldSetup& world, double delay_s)
    : world_(world),
      half_delay_(teleop::secondsToNs(0.5 * delay_s)),
      psms_(world.psms()),
      // The predicted silhouettes as the console draws them: its meshes through its calibrated
      // camera; the left eye alone, the prediction IoU compares left silhouettes.
      mask_camera_(world.rig_calibrated.left, toolMeshes(psms_), world.scene_meshes, maskLook()),
      world_meter_(world) {
  if (!(world.rig == world.rig_calibrated)) camera_true_ = world.rig.left;
  for (std::size_t a = 0; a < psms_.size(); ++a) {
    keypoints_.push_back(tracking::trackerKeypoints(psms_[a].tool().geometry));
    true_psms_.push_back(world.arms[a].truePsm());
  }
}

RunScorer::~RunScorer() = default;

namespace {

/// A status map as RunInfo's (status text, displays) list, in the enum's order.
template <typename Status>
std::vector<std::pair<std::string, std::size_t>> displaysByStatus(
    const std::map<Status, std::size_t>& counts) {
  std::vector<std::pair<std::string, std::size_t>> out;
  for (const auto& [status, displays] : counts)
    out.emplace_back(std::string(console::toString(status)), displays);
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::size_t>> RunScorer::tissueDepthDisplays() const {
  return displaysByStatus(tissue_depth_);
}

std::vector<std::pair<std::string, std::size_t>> RunScorer::frameCameraDisplays() const {
  return displaysByStatus(frame_camera_);
}

std::vector<std::pair<std::string, std::size_t>> RunScorer::viewDisplays() const {
  return displaysByStatus(view_);
}

namespace {

PredictorToolInfo fitInfo(std::size_t displayed, std::size_t dynamic,
                          const std::optional<teleop::SlaveResponseState>& last) {
  PredictorToolInfo info;
  info.dynamic_share =
      displayed == 0 ? 0.0 : static_cast<double>(dynamic) / static_cast<double>(displayed);
  if (last) {
    info.joints_usable = last->joints_usable;
    info.updates = last->updates;
    info.lag_ms = last->lag_ms;
  }
  return info;
}

}  // namespace

std::optional<PredictorToolInfo> RunScorer::cameraPredictorFit() const {
  const PredictorTally& t = camera_predictor_;
  if (!t.last) return std::nullopt;
  return fitInfo(t.displayed, t.dynamic, t.last);
}

std::vector<PredictorToolInfo> RunScorer::predictorFit() const {
  std::vector<PredictorToolInfo> out;
  if (std::none_of(predictor_.begin(), predictor_.end(),
                   [](const PredictorTally& t) { return t.last.has_value(); }))
    return out;
  for (const PredictorTally& t : predictor_)
    out.push_back(fitInfo(t.displayed, t.dynamic, t.last));
  return out;
}

void RunScorer::setDelay(double delay_s) {
  half_delay_ = teleop::secondsToNs(0.5 * delay_s);
}

void RunScorer::accepted(const FrameTruth& truth) {
  shown_truth_ = truth;
}

FrameMetrics& RunScorer::displayed(const console::DisplayRecord& shown) {
  const std::size_t arms = psms_.size();
  if (shown.tools.size() != arms)
    throw Error(
        fmt::format("RunScorer: a display of {} arms, the world has {}", shown.tools.size(), arms));
  predictor_.resize(arms);
  for (std::size_t a = 0; a < arms; ++a) {
    PredictorTally& tally = predictor_[a];
    ++tally.displayed;
    if (shown.tools[a].predictor_model == teleop::PredictorModel::kDynamic) ++tally.dynamic;
    if (shown.tools[a].response) tally.last = shown.tools[a].response;
  }
  if (shown.tissue_depth != console::TissueDepthStatus::kOff) ++tissue_depth_[shown.tissue_depth];
  if (shown.camera.frame != console::FrameCameraStatus::kFixed) {
    ++frame_camera_[shown.camera.frame];
    ++view_[shown.camera.view];
    if (shown.camera.view == console::ViewStatus::kPredicted) {
      ++camera_predictor_.displayed;
      if (shown.camera.predictor_model == teleop::PredictorModel::kDynamic)
        ++camera_predictor_.dynamic;
    }
    if (shown.camera.response) camera_predictor_.last = shown.camera.response;
  }
  const FrameTruth& truth = shown_truth_;
  FrameMetrics fm;
  fm.t = shown.t;
  fm.frame = static_cast<int>(shown.frame_index);
  fm.frame_stamp = shown.frame_stamp;
  fm.tools.resize(arms);
  fm.repeated = shown.repeated;
  fm.stale = shown.stale;
  fm.display_fps = shown.display_fps;
  fm.render_time = shown.render_time_s;
  if (shown.camera.frame != console::FrameCameraStatus::kFixed) {
    fm.camera_ahead_m = shown.camera.ahead_m;
    fm.camera_ahead_rad = shown.camera.ahead_rad;
    fm.camera_moving =
        shown.camera.ahead_m > kCameraMovingM || shown.camera.ahead_rad > kCameraMovingRad;
    if (shown.camera.depth) {
      fm.view_no_data_share = shown.camera.no_data_share;
      fm.warp_time = shown.camera.warp_time_s;
    }
  }
  if (shown.render_time_s > 0.0) fm.render_fps = 1.0 / shown.render_time_s;
  Pending wait{.frame = frames_.size(), .fk = {}, .T_cam_base = {}, .behind_tissue = {}};
  for (std::size_t a = 0; a < arms; ++a) {
    const ArmSetup& arm = world_.arms[a];
    const console::ToolShown& tool = shown.tools[a];
    ToolFrameMetrics& m = fm.tools[a];
    // Kinematics only: where the calibrated hand-eye and the measured joints put the tip,
    // against where it is (the true hand-eye and the true joints, wrist offsets included).
    if (a < truth.p_tip_cam.size())
      m.kinematics_only_tip_error =
          (tool.T_cam_base_calibrated * tool.T_base_tip_shown.translation() - truth.p_tip_cam[a])
              .norm();
    if (tool.tracking) {
      // The corrected kinematics of this frame's joints against its truth.
      if (truth.q.size() == arms && truth.jaw.size() == arms) {
        // The frame's own true hand-eye: with a moving camera, the frame's camera's.
        const Pose& T_cam_base_true =
            a < truth.scene.tools.size() ? truth.scene.tools[a].T_cam_base : arm.T_cam_base_true;
        const TrackingTruth t{true_psms_[a].fk(truth.q[a], truth.jaw[a]), T_cam_base_true,
                              camera_true_};
        evaluateTracking(world_.rig_calibrated.left, tool.fk_measured, tool.T_cam_base,
                         tool.T_cam_base_calibrated, t, keypoints_[a], m);
      }
      m.tracking_confidence = tool.tracking_confidence;
      m.tracking_status = *tool.tracking;
    }
    if (a < truth.occluded.size()) m.occluded = truth.occluded[a];
    m.opacity = tool.opacity;
    m.uncertain = tool.uncertainty != console::Uncertainty::kNone;
    wait.T_cam_base.push_back(tool.T_cam_base_drawn);
    wait.fk.push_back(tool.fk_predicted);
    wait.behind_tissue.push_back(tool.behind_tissue_mask);
    m.tissue_cover_judged = tool.behind_tissue_share;
  }
  if (shown.prediction) pending_.emplace(shown.t + half_delay_, std::move(wait));
  frames_.push_back(std::move(fm));
  return frames_.back();
}

void RunScorer::score(const RobotFrame& frame) {
  const std::size_t arms = psms_.size();
  // Predictions displayed d/2 before this frame was taken: their commands have executed in it.
  // The 1 us slack absorbs the rounding of frame times to whole nanoseconds.
  const auto last = pending_.upper_bound(frame.stamp + 1000);
  const FrameTruth& truth = frame.truth;
  world_meter_.observe(frame);
  // The predictor against the joints measured: needs no truth.
  if (frame.q.size() == arms) {
    for (auto it = pending_.begin(); it != last; ++it)
      for (std::size_t a = 0; a < arms; ++a)
        frames_[it->second.frame].tools[a].prediction_joint_tip_error =
            (it->second.fk[a].T_base_tip().translation() -
             psms_[a].tipPose(frame.q[a]).translation())
                .norm();
  }
  if (truth.tool_masks_left.empty() && truth.p_tip_cam.empty() && truth.scene.tools.empty()) {
    // A real robot's frame (a dataset without ground truth): nothing to score against.
    pending_.erase(pending_.begin(), last);
    return;
  }
  if (truth.tool_masks_left.size() != arms || truth.p_tip_cam.size() != arms ||
      truth.scene.tools.size() != arms)
    throw Error(fmt::format("scorer: frame {} has ground truth for {}, {} and {} arms, not {}",
                            frame.index, truth.tool_masks_left.size(), truth.p_tip_cam.size(),
                            truth.scene.tools.size(), arms));
  if (pending_.begin() != last) {
    const std::vector<std::optional<double>> true_cover = trueTissueCover(truth);
    for (auto it = pending_.begin(); it != last; ++it)
      scorePrediction(it->second, truth, true_cover);
  }
  pending_.erase(pending_.begin(), last);
}

std::vector<std::optional<double>> RunScorer::trueTissueCover(const FrameTruth& truth) {
  const std::size_t arms = psms_.size();
  std::vector<std::optional<double>> cover(arms);
  // A flap follows the true tool and is not in the scorer's scene: no figures.
  if (!truth.scene.T_cam_occluder.empty()) return cover;
  // The true tools through the console's camera (as the console's judgement is), with the
  // tissue and without it.
  SceneState open = truth.scene;
  open.T_cam_fold.clear();
  const SimFrame full = mask_camera_.render(open, EndoscopeOutputs::kSilhouettes);
  std::optional<SimFrame> seen;
  if (!truth.scene.T_cam_fold.empty())
    seen = mask_camera_.render(truth.scene, EndoscopeOutputs::kSilhouettes);
  for (std::size_t a = 0; a < arms; ++a) {
    const auto full_px = static_cast<double>(cv::countNonZero(full.tool_masks_left[a]));
    if (full_px == 0.0) continue;
    const double seen_px =
        seen ? static_cast<double>(cv::countNonZero(seen->tool_masks_left[a])) : full_px;
    cover[a] = 1.0 - seen_px / full_px;
  }
  return cover;
}

void RunScorer::scorePrediction(const Pending& pending, const FrameTruth& truth,
                                const std::vector<std::optional<double>>& true_cover) {
  const std::size_t arms = psms_.size();
  SceneState predicted = truth.scene;  // the rings as they are now: occlusions agree
  for (std::size_t a = 0; a < arms; ++a) {
    predicted.tools[a].fk = pending.fk[a];
    predicted.tools[a].T_cam_base = pending.T_cam_base[a];
  }
  // Drawn on top of the tissue, as the paper's display draws every tool.
  SceneState on_top = predicted;
  on_top.T_cam_fold.clear();
  const SimFrame masks = mask_camera_.render(on_top, EndoscopeOutputs::kSilhouettes);
  FrameMetrics& fm = frames_[pending.frame];
  for (std::size_t a = 0; a < arms; ++a) {
    fm.tools[a].prediction_iou = maskIoU(masks.tool_masks_left[a], truth.tool_masks_left[a]);
    const Vec3 p_pred_cam = pending.T_cam_base[a] * pending.fk[a].T_base_tip().translation();
    fm.tools[a].prediction_tip_error = (p_pred_cam - truth.p_tip_cam[a]).norm();
  }
  // The tissue in front of the tool (issue 31): how much of the true tool it hides, and what
  // the console drew as visible against what is.
  for (std::size_t a = 0; a < arms; ++a) {
    ToolFrameMetrics& m = fm.tools[a];
    m.tissue_cover_true = true_cover[a];
    const cv::Mat& full = masks.tool_masks_left[a];
    const cv::Mat& judged = pending.behind_tissue[a];
    if (judged.empty()) continue;
    // What the console drew as visible: its silhouette less what it judged behind (judged at
    // the depth's scale, so resampled to the image's pixels).
    cv::Mat judged_full;
    cv::resize(judged, judged_full, full.size(), 0.0, 0.0, cv::INTER_NEAREST);
    const cv::Mat visible = full & ~judged_full;
    m.visible_iou = maskIoU(visible, truth.tool_masks_left[a]);
  }
}

}  // namespace sarpd::sim

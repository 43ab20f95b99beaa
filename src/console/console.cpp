#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/console.hpp>
#include <sarpd/console/overlay_rule.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::console {

namespace {

constexpr std::size_t kMaxEvents = 1000;

ConsoleConfig validated(ConsoleConfig config) {
  config.validate();
  return config;
}

/// How long ago an alert's cause last happened is under the hold time.
bool recent(const std::optional<TimeNs>& when, TimeNs now, double hold_s) {
  return when && teleop::nsToSeconds(now - *when) < hold_s;
}

std::string armStateText(const ArmState& s) {
  return fmt::format("{}{}", toString(s.state), s.homed ? "" : ", not homed");
}

}  // namespace

Console::Console(ConsoleConfig config)
    : config_(validated(std::move(config))), renderer_(config_.rig) {
  std::vector<tracking::TrackerTool> tools;
  std::vector<std::vector<render::ToolPartMesh>> tool_parts;
  for (const ConsoleArm& arm : config_.arms) {
    arms_.push_back(Arm{ArmTeleop(arm, config_.options.predictor, tipHistory()),
                        arm.T_cam_base_calibrated, std::nullopt, "", 0.0, std::nullopt});
    const kinematics::Psm& psm = arms_.back().teleop.psm();
    tool_parts.push_back(render::buildToolMeshes(psm.tool().geometry));
    renderer_.addTool(tool_parts.back());
    tools.push_back(
        tracking::makeTrackerTool(arm.name, psm.tool().geometry, arm.T_cam_base_calibrated));
  }
  if (config_.options.tissue.enabled)
    tissue_.emplace(config_.rig, std::move(tool_parts), config_.options.tissue);
  if (config_.ecm) {
    ecm_.emplace(*config_.ecm);
    camera_predictor_.emplace(config_.options.predictor.model, config_.options.predictor.response);
    if (config_.options.camera.view == CameraView::kPredicted)
      view_warp_.emplace(config_.rig, config_.options.camera.warp);
  }
  if (config_.options.tracking) {
    tracker_ = std::make_unique<TrackerRunner>(
        tracking::HandEyeTracker(config_.rig, std::move(tools), config_.options.trackerOptions()),
        config_.options.asynchronous_tracking ? TrackerRunner::Mode::kAsynchronous
                                              : TrackerRunner::Mode::kSynchronous);
  }
}

Console::~Console() = default;

const std::string& Console::armName(std::size_t arm) const {
  return config_.arms.at(arm).name;
}

TimeNs Console::halfDelay() const {
  return teleop::secondsToNs(0.5 * config_.options.delay_s);
}

TimeNs Console::tipHistory() const {
  // A frame compares with the prediction of d/2 before it; keep that and a few seconds more in
  // case frames stop coming.
  return 2 * halfDelay() + teleop::secondsToNs(5.0);
}

void Console::event(TimeNs t, ConsoleEventKind kind, std::optional<std::size_t> arm,
                    std::string text) {
  // The caller holds the lock.
  events_.push_back({t, kind, arm, std::move(text)});
  while (events_.size() > kMaxEvents)
    events_.pop_front();
}

std::vector<ConsoleEvent> Console::takeEvents() {
  const std::lock_guard lock(mutex_);
  std::vector<ConsoleEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

ArmCommand Console::master(std::size_t arm, const teleop::MasterSample& sample) {
  const std::lock_guard lock(mutex_);
  const ArmCommand command = arms_.at(arm).teleop.master(sample);
  if (command.status == CommandStatus::kRefused)
    refused(arm, sample.stamp,
            fmt::format("master sample refused ({})",
                        command.mapping ? teleop::mappingStatusName(*command.mapping) : "?"));
  return command;
}

ArmCommand Console::target(std::size_t arm, const teleop::SlaveTarget& target) {
  const std::lock_guard lock(mutex_);
  const ArmCommand command = arms_.at(arm).teleop.target(target);
  if (command.status == CommandStatus::kRefused)
    refused(arm, target.stamp, "target refused (not finite or out of order)");
  return command;
}

std::optional<kinematics::EcmJoints> Console::camera(const kinematics::EcmJoints& target,
                                                     TimeNs t) {
  if (!ecm_)
    throw Error("console: a camera command, but the console has no ECM (ConsoleConfig.ecm)");
  const std::lock_guard lock(mutex_);
  if (!kinematics::finiteJoints(target)) {
    last_input_refusal_ = t;
    event(t, ConsoleEventKind::kInputRefused, std::nullopt,
          "ECM: camera command refused (not finite)");
    ++refused_camera_commands_;
    return std::nullopt;
  }
  camera_predictor_->command(t, target);
  return target;
}

void Console::refused(std::size_t arm, TimeNs t, const std::string& why) {
  // The caller holds the lock.
  last_input_refusal_ = t;
  event(t, ConsoleEventKind::kInputRefused, arm, fmt::format("{}: {}", armName(arm), why));
}

void Console::setArmState(std::size_t arm, const ArmState& state, TimeNs t) {
  const std::lock_guard lock(mutex_);
  Arm& a = arms_.at(arm);
  const bool was_ready = a.teleop.state().ready();
  const bool changed =
      a.teleop.state().state != state.state || a.teleop.state().homed != state.homed;
  a.teleop.setState(state);
  if (!changed) return;
  if (was_ready && !state.ready())
    event(t, ConsoleEventKind::kArmNotReady, arm,
          fmt::format("{}: {}: no commands are sent to it", armName(arm), armStateText(state)));
  else if (!was_ready && state.ready())
    event(t, ConsoleEventKind::kArmReady, arm,
          fmt::format("{}: enabled and homed: it follows from its next measured joints",
                      armName(arm)));
  else if (!state.ready())
    event(t, ConsoleEventKind::kArmNotReady, arm,
          fmt::format("{}: {}", armName(arm), armStateText(state)));
}

void Console::resync() {
  const std::lock_guard lock(mutex_);
  for (Arm& a : arms_)
    a.teleop.resync();
}

void Console::setHandEye(std::size_t arm, const Pose& T_cam_base, const std::string& source) {
  const std::lock_guard lock(mutex_);
  Arm& a = arms_.at(arm);
  a.T_cam_base_external = T_cam_base;
  a.external_source = source;
}

teleop::Prediction Console::prediction(std::size_t arm) const {
  const std::lock_guard lock(mutex_);
  return arms_.at(arm).teleop.prediction();
}

bool Console::started(std::size_t arm) const {
  const std::lock_guard lock(mutex_);
  return arms_.at(arm).teleop.started();
}

FrameRejection Console::receive(const DelayedFrame& frame, TimeNs t) {
  const FrameRejection verdict = checkFrame(
      frame, shown_ ? &*shown_ : nullptr, arms_.size(),
      cv::Size(config_.rig.left.width, config_.rig.left.height), config_.options.frame_check);
  const std::lock_guard lock(mutex_);
  if (verdict != FrameRejection::kNone) {
    ++rejected_frames_[static_cast<std::size_t>(verdict)];
    last_frame_rejection_ = std::pair{t, verdict};
    event(t, ConsoleEventKind::kFrameRejected, std::nullopt,
          fmt::format("frame {} rejected: {}", frame.index, toString(verdict)));
    return verdict;
  }
  // The joints were measured after the commands sent d/2 before the frame had executed: the
  // prediction of that moment said where the tip would be. The 1 us slack absorbs the rounding
  // of frame times to whole nanoseconds.
  const TimeNs predicted_at = frame.stamp - halfDelay() + 1000;
  if (camera_predictor_) camera_predictor_->observe(frame);
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    Arm& arm = arms_[a];
    if (!frame.q_setpoint.empty())
      arm.teleop.observeResponse(frame.stamp, frame.q_setpoint[a], frame.q[a]);
    if (arm.teleop.measured(frame.q[a], frame.jaw[a]))
      event(t, ConsoleEventKind::kArmStarted, a,
            fmt::format("{}: follows its master from the measured joints", armName(a)));
    const std::optional<Vec3> predicted = arm.teleop.predictedTipAt(predicted_at);
    arm.off_prediction_m =
        predicted ? (arm.teleop.psm().tipPose(frame.q[a]).translation() - *predicted).norm() : 0.0;
  }
  shown_ = frame;
  shown_displayed_ = false;
  return FrameRejection::kNone;
}

const DelayedFrame& Console::shownFrame() const {
  if (!shown_) throw Error("console: no good frame has arrived");
  return *shown_;
}

std::vector<Console::ArmView> Console::armViews() const {
  const std::lock_guard lock(mutex_);
  std::vector<ArmView> out;
  for (const Arm& a : arms_)
    out.push_back({a.teleop.prediction(), a.teleop.started(), a.teleop.state(),
                   a.T_cam_base_external, a.external_source, a.off_prediction_m,
                   a.teleop.lastMapping(), a.teleop.responseState()});
  return out;
}

std::optional<TrackerSnapshot> Console::track(const DelayedFrame& frame, bool fresh,
                                              const std::vector<kinematics::PsmFk>& fk_measured,
                                              const geometry::Pose& T_cam_camref) {
  if (!tracking()) return std::nullopt;
  // A frame's stamp, not the wall clock: the rate of the robot's time, whatever the link does.
  const double rate = config_.options.tracking_rate_hz;
  const bool due =
      !last_tracked_stamp_ || rate == 0.0 || frame.stamp < *last_tracked_stamp_ ||
      frame.stamp - *last_tracked_stamp_ >= teleop::secondsToNs(1.0 / rate) - 1'000'000;
  if (fresh && due) {  // a frame shown again has nothing new
    last_tracked_stamp_ = frame.stamp;
    TrackerFrame job{frame.stamp, frame.left, frame.right, {}, T_cam_camref};
    for (const kinematics::PsmFk& fk : fk_measured)
      job.tools.push_back({fk});
    tracker_->submit(std::move(job));
  }
  return tracker_->latest();
}

const DisplayRecord& Console::display(TimeNs t, std::span<const std::string> alerts) {
  if (!shown_) throw Error("console: display() before any good frame arrived");
  const DelayedFrame& frame = *shown_;
  const bool fresh = !shown_displayed_;
  shown_displayed_ = true;
  const std::size_t n = arms_.size();
  const ConsoleOptions& o = config_.options;
  DisplayRecord& rec = record_;
  rec = {};
  rec.t = t;
  rec.frame_index = frame.index;
  rec.frame_stamp = frame.stamp;
  rec.repeated = !fresh;
  rec.prediction = o.prediction;
  // How late the video is beyond the link's d/2.
  const double late_s = teleop::nsToSeconds(t - frame.stamp - halfDelay());
  rec.stale = late_s > o.stale_after_s;
  // The display rate on the console's clock (simulated in lock-step, wall in real time).
  if (last_display_ && t > *last_display_)
    rec.display_fps = 1e9 / static_cast<double>(t - *last_display_);
  last_display_ = t;
  if (rec.display_fps)
    hud_fps_ = hud_fps_ == 0.0 ? *rec.display_fps : 0.9 * hud_fps_ + 0.1 * *rec.display_fps;

  const std::vector<ArmView> views = armViews();
  std::vector<kinematics::PsmFk> fk_measured;
  for (std::size_t a = 0; a < n; ++a)
    fk_measured.push_back(arms_[a].teleop.psm().fk(frame.q[a], frame.jaw[a]));
  // The frame's camera (a moving endoscope): the hand-eyes are calibrated in the reference one.
  const FrameCamera frame_camera = ecm_ ? ecm_->frame(frame.q_ecm) : FrameCamera{};
  rec.camera.frame = frame_camera.status;
  // The tracker gets the frame (with the joints that came with it); the display draws with the
  // newest hand-eye it has, moved into this frame's camera.
  std::optional<TrackerSnapshot> tracked =
      track(frame, fresh, fk_measured, frame_camera.T_cam_camref);
  if (tracked) {
    const Pose T_cam_camtracked = frame_camera.T_cam_camref * tracked->T_cam_camref.inverse();
    for (tracking::ToolTrackResult& r : tracked->results) {
      r.T_cam_base = T_cam_camtracked * r.T_cam_base;
      r.T_cam_base_ekf = T_cam_camtracked * r.T_cam_base_ekf;
    }
  }
  if (tracked && !tracked->error.empty() && !tracker_failure_said_) {
    tracker_failure_said_ = true;
    const std::lock_guard lock(mutex_);
    event(t, ConsoleEventKind::kTrackerFailed, std::nullopt,
          "the tracker failed (" + tracked->error + "): the calibrated hand-eyes are used");
  }

  std::vector<render::ToolFrameInput> inputs(n);
  render::HudInfo hud{
      .delay_s = o.delay_s, .fps = hud_fps_, .tools = {}, .camera = {}, .alerts = {}};
  if (rec.stale) hud.alerts.push_back(fmt::format("VIDEO STALE: {:.1f} s late", late_s));
  {
    const std::lock_guard lock(mutex_);
    if (last_frame_rejection_ && recent(last_frame_rejection_->first, t, o.alert_hold_s))
      hud.alerts.push_back(
          fmt::format("FRAME REJECTED: {}", toString(last_frame_rejection_->second)));
    if (recent(last_input_refusal_, t, o.alert_hold_s))
      hud.alerts.emplace_back("MASTER INPUT REJECTED: last command held");
  }
  rec.tools.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const ArmView& view = views[a];
    const kinematics::Psm& psm = arms_[a].teleop.psm();
    ToolShown& shown = rec.tools[a];
    shown.state = view.state;
    shown.predictor_model = view.prediction.model;
    shown.response = view.response;
    shown.fk_measured = fk_measured[a];
    shown.T_base_tip_shown = psm.tipPose(frame.q[a]);
    shown.T_cam_base_calibrated = frame_camera.T_cam_camref * arms_[a].T_cam_base_calibrated;
    std::optional<Pose> external = view.T_cam_base_external;
    if (external) external = frame_camera.T_cam_camref * *external;
    const OverlayHandEye handeye =
        overlayHandEye(shown.T_cam_base_calibrated, tracked ? &*tracked : nullptr, a, external,
                       view.external_source);
    shown.T_cam_base = handeye.T_cam_base;
    shown.source = handeye.source;
    if (tracked) {
      const tracking::ToolTrackResult& r = tracked->results[a];
      shown.tracking = r.status;
      shown.tracking_confidence = r.confidence;
      if (arms_[a].last_tracking != r.status) {
        arms_[a].last_tracking = r.status;
        const std::lock_guard lock(mutex_);
        event(t, ConsoleEventKind::kTrackingChanged, a,
              fmt::format("{}: {}", armName(a), tracking::toString(r.status)));
      }
    }
    const bool visible = o.prediction && view.started;
    shown.overlay = !view.started  ? OverlayState::kWaitingForJoints
                    : o.prediction ? OverlayState::kShown
                                   : OverlayState::kPredictionOff;
    const ToolOverlay overlay = toolOverlay(psm, view.prediction, shown.T_base_tip_shown,
                                            handeye.T_cam_base, a, visible, o.opacity);
    inputs[a] = overlay.input;
    shown.fk_predicted = inputs[a].fk;
    if (o.prediction) shown.opacity = overlay.opacity;
    std::string uncertain;
    if (rec.stale) {
      shown.uncertainty = Uncertainty::kVideoStale;
      uncertain = "video stale";
    } else if (tracked && !tracked->error.empty()) {
      shown.uncertainty = Uncertainty::kTrackerFailed;
      uncertain = "tracker failed";
    } else if (tracked && tracked->results[a].status != tracking::TrackStatus::kTracking) {
      shown.uncertainty = Uncertainty::kNotTracking;
      uncertain = std::string(tracking::toString(tracked->results[a].status));
    } else if (view.off_prediction_m > o.follow_tolerance_m) {
      shown.uncertainty = Uncertainty::kOffPrediction;
      uncertain = fmt::format("robot {:.0f} mm off prediction", view.off_prediction_m * 1e3);
    }
    std::string source = handeye.text;
    if (!view.started)
      source = view.state.ready() ? "waiting for its joints"
                                  : fmt::format("not ready ({})", armStateText(view.state));
    else if (view.mapping == teleop::MappingStatus::kClutched)
      source += ", clutch";
    if (view.started && view.response) source += ", " + responseText(*view.response);
    hud.tools.push_back({.name = armName(a),
                         .tracking = std::move(source),
                         .alpha = visible ? inputs[a].alpha : 0.0F,
                         .uncertain = std::move(uncertain)});
    if (!view.state.ready())
      hud.alerts.push_back(
          fmt::format("{} NOT READY: {}: no commands sent", armName(a), armStateText(view.state)));
  }
  if (std::any_of(views.begin(), views.end(), [](const ArmView& v) {
        return v.mapping == teleop::MappingStatus::kOperatorAbsent;
      }))
    hud.alerts.emplace_back("NO OPERATOR: the arms hold");
  for (const std::string& alert : alerts)
    hud.alerts.push_back(alert);
  if (frame_camera.status == FrameCameraStatus::kJointsMissing)
    hud.alerts.emplace_back("ECM JOINTS MISSING: the camera of the last good joints");
  else if (frame_camera.status == FrameCameraStatus::kJointsNotFinite)
    hud.alerts.emplace_back("ECM JOINTS NOT FINITE: the camera of the last good joints");
  // The tissue is judged in the frame's camera, where its depth is.
  if (tissue_) coverByTissue(frame, inputs, fk_measured, rec, hud);
  const auto [left, right] = chooseCamera(frame, frame_camera, inputs, rec, hud);
  for (std::size_t a = 0; a < n; ++a)
    rec.tools[a].T_cam_base_drawn = inputs[a].T_cam_base;
  const auto render_start = std::chrono::steady_clock::now();
  renderer_.setImages(left, right);
  // Sized to the eye's image, and never more than a tenth of it.
  renderer_.setHud(
      render::renderHudWithin(render::hudLines(hud), cv::Size(frame.left.cols, frame.left.rows)));
  (void)renderer_.render(inputs);
  render::StereoArRenderer::finish();
  rec.render_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
  return rec;
}

std::pair<cv::Mat, cv::Mat> Console::chooseCamera(const DelayedFrame& frame,
                                                  const FrameCamera& camera,
                                                  std::span<render::ToolFrameInput> inputs,
                                                  DisplayRecord& rec, render::HudInfo& hud) {
  if (!ecm_) return {frame.left, frame.right};
  std::optional<Pose> T_campred_camref;
  {
    const std::lock_guard lock(mutex_);
    if (const std::optional<CameraPrediction> predicted = camera_predictor_->predict()) {
      T_campred_camref = ecm_->cameraFromReference(predicted->q);
      rec.camera.predictor_model = predicted->model;
    }
    rec.camera.response = camera_predictor_->state();
  }
  std::vector<Vec3> tips;
  for (const render::ToolFrameInput& in : inputs)
    if (in.visible) tips.push_back(in.T_cam_base * in.fk.T_base_tip().translation());
  const ViewChoice choice =
      chooseView(config_.options.camera, camera.T_cam_camref, T_campred_camref, tips);
  rec.camera.view = choice.status;
  hud.camera = fmt::format("camera: {}", toString(choice.status));
  if (choice.status == ViewStatus::kPredicted && rec.camera.response)
    hud.camera += ", " + responseText(*rec.camera.response);
  rec.camera.ahead_m = choice.ahead_m;
  rec.camera.ahead_rad = choice.ahead_rad;
  if (choice.status == ViewStatus::kBehindTools)
    hud.alerts.emplace_back("CAMERA VIEW: the predicted camera is behind a tool: delayed view");
  if (choice.status != ViewStatus::kPredicted || !view_warp_) return {frame.left, frame.right};

  for (render::ToolFrameInput& in : inputs)
    in.T_cam_base = choice.T_view_frame * in.T_cam_base;
  // Where the pair gives no depth, the view is warped on a plane at the tools' depth.
  double plane_depth_m = 0.0;
  for (const Vec3& p : tips)
    plane_depth_m += p.z() / static_cast<double>(tips.size());
  if (!(plane_depth_m > 0.0)) plane_depth_m = 0.1;
  const auto start = std::chrono::steady_clock::now();
  WarpedView warped = view_warp_->warp(frame.left, frame.right, choice.T_view_frame, plane_depth_m);
  rec.camera.warp_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rec.camera.depth = warped.depth;
  rec.camera.no_data_share = warped.no_data_share;
  if (warped.depth != ViewDepthStatus::kMeasured)
    hud.alerts.push_back(fmt::format("VIEW DEPTH: {}: warped on a plane at {:.0f} mm",
                                     toString(warped.depth), 1e3 * plane_depth_m));
  // The tissue's depth is the delayed camera's: no fade is drawn in a view moved from it.
  if (tissue_) renderer_.setOccluderDepth({});
  return {std::move(warped.left), std::move(warped.right)};
}

void Console::coverByTissue(const DelayedFrame& frame,
                            std::span<const render::ToolFrameInput> inputs,
                            std::span<const kinematics::PsmFk> fk_measured, DisplayRecord& rec,
                            render::HudInfo& hud) {
  const TissueOcclusionOptions& o = tissue_->options();
  std::vector<ToolPlacement> predicted;
  std::vector<ToolPlacement> measured;
  for (std::size_t a = 0; a < inputs.size(); ++a) {
    predicted.push_back({inputs[a].fk, inputs[a].T_cam_base, inputs[a].visible});
    measured.push_back({fk_measured[a], rec.tools[a].T_cam_base, true});
  }
  const auto start = std::chrono::steady_clock::now();
  TissueCover cover = tissue_->measure(frame.left, frame.right, predicted, measured);
  rec.tissue_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rec.tissue_depth = cover.status;
  rec.tissue_valid_share = cover.valid_share;
  rec.tissue_scale = cover.scale;
  if (cover.status == TissueDepthStatus::kNoValidPixels ||
      cover.status == TissueDepthStatus::kMonoCamera)
    hud.alerts.push_back(
        fmt::format("TISSUE DEPTH: {}: tools drawn on top", toString(cover.status)));
  for (std::size_t a = 0; a < cover.tools.size() && a < rec.tools.size(); ++a) {
    if (!cover.tools[a]) continue;
    ToolShown& shown = rec.tools[a];
    shown.behind_tissue_share = cover.tools[a]->share();
    shown.behind_tissue_mask = std::move(cover.tools[a]->occluded_mask);
    if (*shown.behind_tissue_share >= o.behind_tissue_share && a < hud.tools.size())
      hud.tools[a].tracking +=
          fmt::format(", behind tissue {:.0f}%", 100.0 * *shown.behind_tissue_share);
  }
  if (cover.status == TissueDepthStatus::kMeasured) {
    renderer_.setOccluderDepth({.z_left_m = std::move(cover.z_left_m),
                                .margin_m = o.margin_m,
                                .occluded_alpha = o.occluded_alpha});
  } else {
    renderer_.setOccluderDepth({});
  }
}

cv::Mat Console::readEye(render::Eye eye) {
  return renderer_.readEye(eye);
}

cv::Mat Console::readSideBySide() {
  return renderer_.readLayout(render::OutputLayout::kSideBySide);
}

std::optional<TrackerSnapshot> Console::tracker() const {
  if (!tracker_) return std::nullopt;
  return tracker_->latest();
}

void Console::finishTracking() {
  if (tracker_) tracker_->drain();
}

RejectedInputs Console::rejections() const {
  const std::lock_guard lock(mutex_);
  RejectedInputs r;
  r.frames = rejected_frames_;
  for (const Arm& a : arms_)
    r.master_commands += a.teleop.refused();
  r.camera_commands = refused_camera_commands_;
  return r;
}

void Console::setDelay(double delay_s) {
  ConsoleOptions changed = config_.options;
  changed.delay_s = delay_s;
  changed.validate();
  config_.options = changed;
  const std::lock_guard lock(mutex_);
  for (Arm& a : arms_)
    a.teleop.setHistory(tipHistory());
}

void Console::setPrediction(bool on) {
  config_.options.prediction = on;
}

void Console::setOpacity(const teleop::OpacityOptions& opacity) {
  opacity.validate();
  config_.options.opacity = opacity;
}

}  // namespace sarpd::console

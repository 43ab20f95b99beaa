#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/sim/scene_state.hpp>
#include <sarpd/sim/silhouette.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/simulated_psm.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kOptions = "LockstepPipelineOptions";
constexpr std::size_t kArms = kPegArmCount;

using Targets = std::array<teleop::SlaveTarget, kArms>;

/// What travels back from the robot: the camera frame and the joints measured with it (one stamp).
struct RobotFrame {
  SimFrame frame;
  std::array<kinematics::PsmJoints, kArms> q{};
  std::array<double, kArms> jaw{};
};

/// A displayed frame whose prediction waits for the camera frame showing its execution.
struct PendingPrediction {
  std::size_t frame = 0;  ///< index into the result's frames
  std::array<kinematics::PsmFk, kArms> fk;
};

void requirePositiveFinite(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0)
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
}

void requireNonNegativeFinite(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0)
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and >= 0, got {}", v));
}

/// A unit vector from two uniform draws (uniform on the sphere), platform-independent.
Vec3 unitVector(std::uint64_t seed, std::uint64_t index) {
  const double z =
      2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index)) - 1.0;
  const double phi = 2.0 * std::numbers::pi *
                     teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index + 1));
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// T_cam_base_true = T_cam_base_calibrated * T_error, T_error a translation of error_m and a
/// rotation of error_rad about directions drawn from the seed (one pair per arm).
Pose trueHandEye(const Pose& T_cam_base_cal, double error_m, double error_rad, std::uint64_t seed,
                 std::size_t arm) {
  const std::uint64_t base = 4 * static_cast<std::uint64_t>(arm);
  Pose T_error = Pose::Identity();
  T_error.translation() = error_m * unitVector(seed, base);
  T_error.linear() = Eigen::AngleAxisd(error_rad, unitVector(seed, base + 2)).toRotationMatrix();
  return T_cam_base_cal * T_error;
}

/// Frame k's time: the nearest nanosecond to k / rate, so that a delay of a whole number of
/// frame periods maps frame k to frame k + n exactly.
TimeNs frameTime(std::uint64_t k, double rate_hz) {
  return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
}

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

}  // namespace

void LockstepPipelineOptions::validate() const {
  requireNonNegativeFinite(delay_s, "delay_s");
  if (delay_s > 60.0)
    throw Error::inOptions(kOptions, "delay_s", fmt::format("must be <= 60 s, got {}", delay_s));
  requirePositiveFinite(duration_s, "duration_s");
  if (duration_s > 3600.0)
    throw Error::inOptions(kOptions, "duration_s",
                           fmt::format("must be <= 3600 s, got {}", duration_s));
  requirePositiveFinite(frame_rate_hz, "frame_rate_hz");
  if (frame_rate_hz > 240.0)
    throw Error::inOptions(kOptions, "frame_rate_hz",
                           fmt::format("must be <= 240 Hz, got {}", frame_rate_hz));
  requirePositiveFinite(control_rate_hz, "control_rate_hz");
  if (control_rate_hz < 100.0 || control_rate_hz > 10000.0)
    throw Error::inOptions(kOptions, "control_rate_hz",
                           fmt::format("must be in [100, 10000] Hz, got {}", control_rate_hz));
  requireNonNegativeFinite(handeye_error_mm, "handeye_error_mm");
  if (handeye_error_mm > 100.0)
    throw Error::inOptions(kOptions, "handeye_error_mm",
                           fmt::format("must be <= 100 mm, got {}", handeye_error_mm));
  requireNonNegativeFinite(handeye_error_deg, "handeye_error_deg");
  if (handeye_error_deg > 90.0)
    throw Error::inOptions(kOptions, "handeye_error_deg",
                           fmt::format("must be <= 90 deg, got {}", handeye_error_deg));
  requireNonNegativeFinite(warmup_s, "warmup_s");
  if (calibration.empty())
    throw Error::inOptions(kOptions, "calibration", "the endoscope calibration file is not set");
}

LockstepPipeline::LockstepPipeline(LockstepPipelineOptions options) : options_(std::move(options)) {
  options_.validate();
}

LockstepResult LockstepPipeline::run(const LockstepFrameSink& sink) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const LockstepPipelineOptions& o = options_;

  // The world: the task, the arms, the true hand-eye.
  PegTransferOperatorOptions operator_options;
  operator_options.seed = o.seed;
  const PegTransferOperator op(defaultPegTransferSetup(), operator_options);
  const PegTransferSetup& setup = op.setup();
  const camera::StereoRig rig = camera::readOpenCvStereoCalibration(o.calibration, 1e-3);

  std::vector<kinematics::Psm> psms;
  std::array<Pose, kArms> T_cam_base_cal;
  std::array<Pose, kArms> T_cam_base_true;
  std::vector<teleop::TeleopMapping> mappings;
  std::vector<teleop::SimulatedPsm> slaves;
  std::vector<teleop::Predictor> predictors;
  std::vector<std::vector<render::ToolPartMesh>> tool_meshes;
  RunInfo run;
  run.scenario = "peg-transfer";
  run.seed = o.seed;
  run.delay_s = o.delay_s;
  run.prediction_enabled = o.prediction;
  run.tracking_enabled = false;  // no tracker yet: the console uses the calibrated hand-eye
  for (std::size_t a = 0; a < kArms; ++a) {
    const PegTransferArm& arm = setup.arms[a];
    psms.emplace_back(kinematics::builtinArm(arm.arm_model),
                      kinematics::builtinTool(arm.tool_model));
    T_cam_base_cal[a] = arm.T_cam_base;
    T_cam_base_true[a] = trueHandEye(arm.T_cam_base, 1e-3 * o.handeye_error_mm,
                                     o.handeye_error_deg * std::numbers::pi / 180.0, o.seed, a);
    const teleop::SlaveTarget initial = op.initialTarget(static_cast<PegArm>(a));
    const kinematics::IkResult q0 = kinematics::ik(psms[a], initial.T_base_tip, {});
    if (q0.status == kinematics::IkStatus::kUnreachable)
      throw Error(fmt::format("lock-step pipeline: the start pose of {} is unreachable", arm.name));
    mappings.emplace_back(arm.mapping, initial);
    slaves.emplace_back(psms[a], teleop::SimulatedPsmOptions{}, q0.q, initial.jaw);
    predictors.emplace_back(psms[a], teleop::PredictorOptions{}, q0.q, initial.jaw);
    tool_meshes.push_back(render::buildToolMeshes(psms[a].tool().geometry));
    run.tool_names.push_back(arm.name);
  }

  // Rendering: the endoscope (true world), a clean copy of it for the predicted silhouettes, and
  // the console's AR display.
  render::GlContext context({.width = 2 * rig.left.width, .height = rig.left.height});
  const SceneMeshes scene_meshes = sceneMeshesForLayout(setup.layout);
  EndoscopeLookOptions look;
  look.seed = o.seed;
  EndoscopeRenderer camera(rig, tool_meshes, scene_meshes, look);
  EndoscopeLookOptions mask_look;
  mask_look.blur_sigma_px = 0.0;
  mask_look.noise_sigma = 0.0;
  mask_look.vignetting = 0.0;
  mask_look.tissue_texture_px = 16;
  mask_look.tissue_veins = 0;
  EndoscopeRenderer mask_camera(rig, tool_meshes, scene_meshes, mask_look);
  render::StereoArRenderer display(rig);
  for (const auto& parts : tool_meshes)
    display.addTool(parts);

  // The link, one channel per direction (eq. 3).
  teleop::DelayChannelOptions link;
  link.delay_s = 0.5 * o.delay_s;
  link.seed = o.seed;
  teleop::DelayChannel<Targets> to_robot(link);
  teleop::DelayChannel<RobotFrame> to_console(link);
  const TimeNs half_delay = to_robot.delayNs();

  // The rings: where they are and which arm holds them (events come in master time and happen
  // on the robot d/2 later).
  SceneState world = sceneStateForLayout(setup.layout);
  std::vector<PegTransferEvent> events = op.events();
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& x, const auto& y) { return x.stamp < y.stamp; });
  std::size_t next_event = 0;
  std::vector<std::optional<std::size_t>> ring_holder(world.T_cam_ring.size());
  std::vector<Pose> T_tip_ring(world.T_cam_ring.size(), Pose::Identity());

  const TimeNs end = teleop::secondsToNs(o.duration_s);
  const TimeNs control_period = teleop::secondsToNs(1.0 / o.control_rate_hz);
  std::uint64_t master_index = 0;
  std::uint64_t frame_index = 0;
  teleop::SimulatedClock clock;
  TimeNs last_t = 0;

  MetricsAccumulator accumulator(MetricsOptions{.warmup_s = o.warmup_s});
  std::vector<FrameMetrics> frames;
  std::multimap<TimeNs, PendingPrediction> pending;  // keyed by the execution time on the robot
  double hud_fps = 0.0;
  const teleop::OpacityOptions opacity_options;

  while (true) {
    TimeNs t = std::min(static_cast<TimeNs>(master_index) * control_period,
                        frameTime(frame_index, o.frame_rate_hz));
    if (const auto d = to_robot.nextDeliveryTime()) t = std::min(t, *d);
    if (const auto d = to_console.nextDeliveryTime()) t = std::min(t, *d);
    if (t > end) break;
    clock.set(t);

    // 1. Console: the operator's sample through the mapping, predicted, sent to the robot.
    if (t == static_cast<TimeNs>(master_index) * control_period) {
      Targets targets;
      for (std::size_t a = 0; a < kArms; ++a) {
        mappings[a].update(op.sample(static_cast<PegArm>(a), t));
        targets[a] = mappings[a].target();
        predictors[a].update(targets[a]);
      }
      to_robot.send(targets, t, clock);
      ++master_index;
    }

    // 2. Robot: commands that arrive now.
    for (const auto& envelope : to_robot.receive(clock)) {
      for (std::size_t a = 0; a < kArms; ++a)
        slaves[a].servo(envelope.payload[a]);
    }
    for (auto& slave : slaves)
      slave.step(teleop::nsToSeconds(t - last_t));
    last_t = t;

    // 3. Robot: the endoscope frame of this instant, with the true hand-eye.
    if (t == frameTime(frame_index, o.frame_rate_hz)) {
      std::array<Pose, kArms> T_cam_tip_true;
      world.tools.clear();
      for (std::size_t a = 0; a < kArms; ++a) {
        ToolSceneState tool;
        tool.fk = psms[a].fk(slaves[a].measuredJoints(), slaves[a].measuredJaw());
        tool.T_cam_base = T_cam_base_true[a];
        T_cam_tip_true[a] = T_cam_base_true[a] * tool.fk.T_base_tip();
        world.tools.push_back(tool);
      }
      while (next_event < events.size() && events[next_event].stamp + half_delay <= t) {
        const PegTransferEvent& e = events[next_event++];
        if (e.ring >= world.T_cam_ring.size()) continue;
        const std::size_t a = index(e.arm);
        if (e.kind == PegTransferEvent::Kind::kGrasp) {
          ring_holder[e.ring] = a;
          T_tip_ring[e.ring] = T_cam_tip_true[a].inverse() * world.T_cam_ring[e.ring];
        } else if (ring_holder[e.ring] == a) {
          ring_holder[e.ring].reset();
        }
      }
      for (std::size_t r = 0; r < world.T_cam_ring.size(); ++r) {
        if (ring_holder[r]) world.T_cam_ring[r] = T_cam_tip_true[*ring_holder[r]] * T_tip_ring[r];
      }
      world.frame_index = frame_index;
      RobotFrame robot_frame;
      robot_frame.frame = camera.render(world);

      // Predictions displayed d/2 ago whose commands have now executed: compare silhouettes
      // (the rings as they are now, so that occlusions agree) and tips.
      const auto last = pending.upper_bound(t + 1000);
      for (auto it = pending.begin(); it != last; ++it) {
        SceneState predicted = world;
        for (std::size_t a = 0; a < kArms; ++a) {
          predicted.tools[a].fk = it->second.fk[a];
          predicted.tools[a].T_cam_base = T_cam_base_cal[a];
        }
        const SimFrame masks = mask_camera.render(predicted);
        FrameMetrics& fm = frames[it->second.frame];
        for (std::size_t a = 0; a < kArms; ++a) {
          fm.tools[a].prediction_iou =
              maskIoU(masks.tool_masks_left[a], robot_frame.frame.tool_masks_left[a]);
          const Vec3 p_pred_cam = T_cam_base_cal[a] * it->second.fk[a].T_base_tip().translation();
          fm.tools[a].prediction_tip_error = (p_pred_cam - T_cam_tip_true[a].translation()).norm();
        }
      }
      pending.erase(pending.begin(), last);

      for (std::size_t a = 0; a < kArms; ++a) {
        robot_frame.q[a] = slaves[a].measuredJoints();
        robot_frame.jaw[a] = slaves[a].measuredJaw();
      }
      to_console.send(std::move(robot_frame), t, clock);
      ++frame_index;
    }

    // 4. Console: delayed frames arrive and are displayed with the prediction over them.
    for (auto& envelope : to_console.receive(clock)) {
      const RobotFrame& delayed = envelope.payload;
      FrameMetrics fm;
      fm.t = t;
      fm.frame = static_cast<int>(delayed.frame.frame_index);
      fm.tools.resize(kArms);
      std::vector<render::ToolFrameInput> inputs(kArms);
      render::HudInfo hud{.delay_s = o.delay_s, .fps = hud_fps, .tools = {}};
      PendingPrediction wait{.frame = frames.size(), .fk = {}};
      for (std::size_t a = 0; a < kArms; ++a) {
        const teleop::Prediction& p = predictors[a].current();
        const Pose T_base_tip_shown = psms[a].tipPose(delayed.q[a]);
        // eq. 7-8: the prediction against the FK of the joints that came with this image.
        const double alpha = teleop::opacity(p.T_base_tip.translation(),
                                             T_base_tip_shown.translation(), opacity_options);
        // Kinematics only: where the calibrated hand-eye puts the tip against where it is.
        fm.tools[a].kinematics_only_tip_error =
            (T_cam_base_cal[a] * T_base_tip_shown.translation() -
             T_cam_base_true[a] * T_base_tip_shown.translation())
                .norm();
        inputs[a].fk = psms[a].fk(p.q, p.jaw);
        inputs[a].T_cam_base = T_cam_base_cal[a];
        inputs[a].alpha = static_cast<float>(alpha);
        inputs[a].outline = true;
        inputs[a].colour_rgb =
            a == 0 ? Eigen::Vector3f(0.55F, 0.8F, 1.0F) : Eigen::Vector3f(1.0F, 0.85F, 0.45F);
        inputs[a].visible = o.prediction;
        wait.fk[a] = inputs[a].fk;
        if (o.prediction) fm.tools[a].opacity = alpha;
        hud.tools.push_back({.name = setup.arms[a].name,
                             .tracking = "off (calibrated hand-eye)",
                             .alpha = o.prediction ? static_cast<float>(alpha) : 0.0F});
      }
      const auto render_start = std::chrono::steady_clock::now();
      display.setImages(delayed.frame.left, delayed.frame.right);
      display.setHud(render::renderHud(render::hudLines(hud)));
      (void)display.render(inputs);
      render::StereoArRenderer::finish();
      const double render_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
      if (render_s > 0.0) {
        fm.render_fps = 1.0 / render_s;
        hud_fps = hud_fps == 0.0 ? *fm.render_fps : 0.9 * hud_fps + 0.1 * *fm.render_fps;
      }
      if (sink) {
        sink(composeVideoFrame(display.readLayout(render::OutputLayout::kSideBySide),
                               delayed.frame.left, delayed.frame.right),
             std::min(1.0, teleop::nsToSeconds(t) / o.duration_s));
      }
      if (o.prediction) pending.emplace(t + half_delay, wait);
      frames.push_back(std::move(fm));
    }
  }

  for (const FrameMetrics& fm : frames)
    accumulator.add(fm);
  LockstepResult result;
  result.summary = accumulator.summary();
  result.frames = std::move(frames);
  result.run = std::move(run);
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sarpd::sim

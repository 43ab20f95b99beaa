#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::sim {
namespace {

PipelineOptions shortRun() {
  PipelineOptions o;
  o.delay_s = 1.0;
  o.duration_s = 3.0;
  o.handeye_error_mm = 0.0;
  o.handeye_error_deg = 0.0;
  o.wrist_offset_deg = 0.0;  // the exact checks below; WristOffsets... has them on
  // The exact checks draw with the calibrated (= true) hand-eye; the tracker's estimate would be
  // a fraction of a millimetre off. TrackingCorrectsTheWrongCalibration has it on.
  o.tracking = false;
  o.calibration = sarpd::davinciCalibrationFile();
  return o;
}

// The demo criterion on a shorter run: with the calibration 8 mm / 4 deg off, the tracker
// brings the predicted silhouettes onto the true ones (prediction IoU mean >= 0.9) and the tracked
// tip far below the kinematics-only error; every tool is tracked most of the time. Without the
// tracker the same run's IoU is much lower.
TEST(LockstepPipeline, TrackingCorrectsTheWrongCalibration) {
  PipelineOptions o;
  o.delay_s = 1.0;
  o.duration_s = 6.0;
  o.calibration = sarpd::davinciCalibrationFile();
  const PipelineResult tracked = runLockstep(o);
  ASSERT_TRUE(tracked.run.tracking_enabled);
  ASSERT_TRUE(tracked.summary.prediction_iou.all.has_value());
  ASSERT_TRUE(tracked.summary.tracking_tip_error.all.has_value());
  EXPECT_GE(tracked.summary.prediction_iou.all->mean, 0.9);
  EXPECT_LT(tracked.summary.tracking_tip_error.all->mean,
            0.25 * tracked.summary.kinematics_only_tip_error.all->mean);
  ASSERT_TRUE(tracked.summary.tracking_share.has_value());
  EXPECT_GE(*tracked.summary.tracking_share, 0.8);
  o.tracking = false;
  const PipelineResult calibrated = runLockstep(o);
  EXPECT_FALSE(calibrated.summary.tracking_tip_error.all.has_value());
  EXPECT_LT(calibrated.summary.prediction_iou.all->mean,
            tracked.summary.prediction_iou.all->mean - 0.1);
  std::printf(
      "prediction IoU mean %.3f tracked, %.3f calibrated; tip %.2f mm tracked, %.2f mm "
      "kinematics only\n",
      tracked.summary.prediction_iou.all->mean, calibrated.summary.prediction_iou.all->mean,
      1e3 * tracked.summary.tracking_tip_error.all->mean,
      1e3 * tracked.summary.kinematics_only_tip_error.all->mean);
}

// Issue 6's occlusion criterion: a flap of tissue hides PSM1 for 2 s. The tracker reports it lost
// while it is hidden, and tracking again within 1 s of its showing again; the other tool is not
// disturbed, and the frames' ground truth says which tool was hidden.
TEST(LockstepPipeline, AnOccludedToolIsLostThenReacquired) {
  PipelineOptions o;
  o.delay_s = 1.0;
  o.duration_s = 6.5;
  o.calibration = sarpd::davinciCalibrationFile();
  o.occlusions.push_back(parseOcclusion("PSM1:2.5:2"));
  // Seed 2: while PSM1 is hidden, its region searches find tool-like patches elsewhere (the
  // share chain's best at 0.44-0.54, half the pixels of the lock in view), which a lost tool
  // must refuse (acquisition.lost_min_view_share; 8.9 mm mean without it, docs/tracking.md).
  o.seed = 2;
  const PipelineResult r = runLockstep(o);
  ASSERT_EQ(r.summary.occlusions.size(), 1U);
  const OcclusionSummary& occ = r.summary.occlusions[0];
  EXPECT_EQ(r.run.tool_names[occ.tool], "PSM1");
  ASSERT_TRUE(occ.end.has_value());
  EXPECT_NEAR(teleop::nsToSeconds(*occ.end - occ.start), 2.0, 0.05);
  ASSERT_TRUE(occ.lost_after_s.has_value());
  EXPECT_LT(*occ.lost_after_s, 1.0);
  ASSERT_TRUE(occ.reacquired_after_s.has_value());
  EXPECT_LE(*occ.reacquired_after_s, 1.0);
  // The other tool kept tracking throughout.
  const std::size_t other = 1 - occ.tool;
  int other_lost = 0;
  for (const FrameMetrics& f : r.frames)
    other_lost += f.tools[other].tracking_status == tracking::TrackStatus::kLost ? 1 : 0;
  EXPECT_EQ(other_lost, 0);
  ASSERT_TRUE(r.summary.tracking_tip_error.per_tool[occ.tool].has_value());
  EXPECT_LT(r.summary.tracking_tip_error.per_tool[occ.tool]->mean, 1e-3);
  std::printf("lost after %.2f s, tracking again %.2f s after it showed; tip %.2f mm\n",
              *occ.lost_after_s, *occ.reacquired_after_s,
              1e3 * r.summary.tracking_tip_error.per_tool[occ.tool]->mean);
  // An unknown arm is named; a dataset's images are recorded, so it takes no occlusion.
  PipelineOptions bad = o;
  bad.occlusions[0].arm = "PSM9";
  EXPECT_NE(testing::errorOf([&] { (void)makePipelineParts(bad); }).find("PSM9"),
            std::string::npos);
  PipelineOptions replay = o;
  replay.dataset = "some-dataset";
  EXPECT_NE(testing::errorOf([&] { replay.validate(); }).find("occlusions"), std::string::npos);
}

// Issue 31: the scripted camera control re-frames the view from 3 s (its first move, at up to
// 20 deg/s). In this exact world (no hand-eye error, tracking off), the tools drawn from the
// predicted camera over the warped delayed images land on the true future view while the camera
// moves; drawn in the delayed image's camera (--view delayed), they do not. A window of frames
// without the ECM's joints is said, and the last good camera kept.
TEST(LockstepPipeline, AMovingCameraIsPredictedAndTheDelayedViewIsNot) {
  PipelineOptions o = shortRun();
  o.duration_s = 5.2;
  o.delay_s = 0.4;
  o.warmup_s = 0.5;
  o.image_width = 360;  // half the calibration's: faster under ASan
  o.image_height = 288;
  o.ecm = EcmMode::kScripted;
  o.faults.name = "ecm-missing";
  o.faults.ecm_missing.push_back({3.3, 3.5});
  const PipelineResult predicted = runLockstep(o);
  const MetricsSummary& s = predicted.summary;
  ASSERT_GE(s.camera_moving_frames, 10U);
  ASSERT_TRUE(s.prediction_iou_moving.all);
  EXPECT_GE(s.prediction_iou_moving.all->mean, 0.85);
  ASSERT_TRUE(s.view_no_data_share.all);
  EXPECT_GT(s.view_no_data_share.all->max, 0.0);
  const nlohmann::json j = metricsJson(s, predicted.run);
  EXPECT_EQ(j["camera"]["ecm"], "scripted");
  EXPECT_GT(j["camera"]["view_status"].value("predicted", 0), 0) << j["camera"].dump();
  EXPECT_GT(j["camera"]["frame_status"].value("ECM joints missing", 0), 0) << j["camera"].dump();
  EXPECT_GT(j["camera"]["frame_status"].value("measured", 0), 0);

  o.view = sarpd::console::CameraView::kDelayed;
  const PipelineResult delayed = runLockstep(o);
  ASSERT_EQ(delayed.summary.camera_moving_frames, s.camera_moving_frames);
  ASSERT_TRUE(delayed.summary.prediction_iou_moving.all);
  EXPECT_LT(delayed.summary.prediction_iou_moving.all->mean,
            s.prediction_iou_moving.all->mean - 0.2);
  std::printf(
      "while the camera moves (%zu frames): prediction IoU %.3f predicted view, %.3f "
      "delayed view; no data up to %.2f of the view\n",
      s.camera_moving_frames, s.prediction_iou_moving.all->mean,
      delayed.summary.prediction_iou_moving.all->mean, s.view_no_data_share.all->max);
}

// Issue 31: a fold of tissue over the right half of the board, where PSM1 starts. The console's
// depth from the delayed pair finds the tissue in front of the predicted PSM1 (its judged share
// near the true one, no covered frame missed), and PSM2, in the open, is not judged behind
// anything.
TEST(LockstepPipeline, TissueInFrontOfAToolIsFoundInTheDelayedPair) {
  PipelineOptions o = shortRun();
  o.duration_s = 2.0;
  o.delay_s = 0.2;  // the predictions are scored from the start, while PSM1 is near its rest
  o.warmup_s = 0.3;
  o.image_width = 360;  // half the calibration's: faster under ASan
  o.image_height = 288;
  TissueFoldShape fold;
  // Over the right half of the board: PSM1 rests 4 cm right of its centre, 2.5 cm above it.
  fold.centre_x_m = 0.04;
  fold.width_m = 0.06;
  fold.length_m = 0.08;
  fold.height_m = 0.05;
  o.tissue_fold = fold;
  o.tissue.enabled = true;
  const PipelineResult r = runLockstep(o);
  const MetricsSummary& s = r.summary;
  ASSERT_GE(s.covered_tool_frames, 10U);
  ASSERT_TRUE(s.visible_iou_covered.all && s.on_top_iou_covered.all);
  // Mostly hidden here (the 30 s figures of docs/tissue.md have partly hidden tools): the
  // visible part is small, and what the console drew of it is no worse than the tool on top.
  EXPECT_GE(s.visible_iou_covered.all->mean, s.on_top_iou_covered.all->mean);
  ASSERT_TRUE(s.tissue_missed_share);
  EXPECT_LT(*s.tissue_missed_share, 0.2);
  const std::size_t psm1 = r.run.tool_names[0] == "PSM1" ? 0 : 1;
  ASSERT_TRUE(s.tissue_cover_judged.per_tool[1 - psm1]);
  EXPECT_LT(s.tissue_cover_judged.per_tool[1 - psm1]->mean, 0.02);
  ASSERT_TRUE(s.tissue_cover_error.all);
  EXPECT_LT(s.tissue_cover_error.all->mean, 0.1);
  std::printf(
      "covered %zu tool-frames: visible IoU %.3f, on top %.3f; missed %.2f, share error "
      "%.3f\n",
      s.covered_tool_frames, s.visible_iou_covered.all->mean, s.on_top_iou_covered.all->mean,
      *s.tissue_missed_share, s.tissue_cover_error.all->mean);
  // Every display's status is counted for metrics.json, by its text.
  const nlohmann::json j = metricsJson(s, r.run);
  ASSERT_TRUE(j["occlusion"]["depth_status"].contains("measured")) << j["occlusion"].dump();
  std::size_t displays = 0;
  for (const auto& [status, n] : r.run.tissue_depth_displays)
    displays += n;
  EXPECT_EQ(displays, r.frames.size());
  // Without the console's depth, the same run judges nothing and draws on top.
  o.tissue.enabled = false;
  const PipelineResult on_top = runLockstep(o);
  EXPECT_FALSE(on_top.summary.visible_iou_covered.all);
  EXPECT_FALSE(on_top.summary.tissue_cover_judged.all);
  EXPECT_EQ(on_top.summary.covered_tool_frames, s.covered_tool_frames);
}

TEST(PipelineOptions, ValidateNamesTheField) {
  const auto message = [](const PipelineOptions& o) {
    return testing::errorOf([&] { o.validate(); });
  };
  EXPECT_EQ(message(shortRun()), "");
  PipelineOptions o = shortRun();
  o.delay_s = -1.0;
  EXPECT_NE(message(o).find("delay_s"), std::string::npos) << message(o);
  o = shortRun();
  o.duration_s = 0.0;
  EXPECT_NE(message(o).find("duration_s"), std::string::npos);
  o = shortRun();
  o.frame_rate_hz = std::nan("");
  EXPECT_NE(message(o).find("frame_rate_hz"), std::string::npos);
  o = shortRun();
  o.control_rate_hz = 50.0;
  EXPECT_NE(message(o).find("control_rate_hz"), std::string::npos);
  o = shortRun();
  o.handeye_error_mm = -1.0;
  EXPECT_NE(message(o).find("handeye_error_mm"), std::string::npos);
  o = shortRun();
  o.handeye_error_deg = 1e3;
  EXPECT_NE(message(o).find("handeye_error_deg"), std::string::npos);
  o = shortRun();
  o.scenario = "no-such-task";
  EXPECT_NE(message(o).find("PipelineOptions.scenario"), std::string::npos) << message(o);
  EXPECT_NE(message(o).find("davinci-replay"), std::string::npos) << message(o);
  o = shortRun();
  o.calibration.clear();
  EXPECT_NE(message(o).find("calibration"), std::string::npos);
  EXPECT_THROW((void)runLockstep(o), Error);
}

// The timing of the whole loop: with the true hand-eye the predicted silhouette drawn at console
// time t must match the one the camera shows d/2 later (the predictor runs the slave's servo
// step), so the IoU is near 1 once predictions meet executed commands. A prediction shifted by
// one control period or one frame would lose overlap on the moving tools.
TEST(LockstepPipeline, TrueHandEyeGivesHighPredictionIou) {
  int video_frames = 0;
  cv::Size size;
  const PipelineResult a = runLockstep(shortRun(), [&](const cv::Mat& frame, double progress) {
    ++video_frames;
    size = frame.size();
    EXPECT_GE(progress, 0.0);
    EXPECT_LE(progress, 1.0);
  });
  // Frames arrive from d/2 on at 30 Hz: (3 - 0.5) s * 30 + 1.
  EXPECT_EQ(a.frames.size(), 76u);
  EXPECT_EQ(video_frames, 76);
  EXPECT_EQ(size, cv::Size(2 * 720, 576 + 288));
  EXPECT_EQ(a.run.scenario, "peg-transfer");
  ASSERT_TRUE(a.summary.prediction_iou.all.has_value());
  EXPECT_GE(a.summary.prediction_iou.all->mean, 0.9);
  // Stricter: every frame agrees (a prediction compared two frames too early gave min 0.93).
  EXPECT_GE(a.summary.prediction_iou.all->min, 0.99);
  std::printf("prediction IoU mean %.4f min %.4f over %zu samples; tip error mean %.3f mm\n",
              a.summary.prediction_iou.all->mean, a.summary.prediction_iou.all->min,
              a.summary.prediction_iou.all->count, 1e3 * a.summary.prediction_tip_error.all->mean);
  // The predictor runs the slave's servo step on the same targets: the same tip.
  ASSERT_TRUE(a.summary.prediction_tip_error.all.has_value());
  EXPECT_LT(a.summary.prediction_tip_error.all->max, 1e-9);
  // The tools do move in that time: the prediction is more than the opacity threshold (5.3 mm)
  // away from the delayed image's tools at some frame, so the IoU is not that of still tools.
  ASSERT_TRUE(a.summary.opacity.all.has_value());
  EXPECT_GT(a.summary.opacity.all->max, 0.05);
  // Kinematics only: with the true hand-eye there is no error.
  ASSERT_TRUE(a.summary.kinematics_only_tip_error.all.has_value());
  EXPECT_LT(a.summary.kinematics_only_tip_error.all->max, 1e-9);
  // The display rate on the simulated clock: one frame per 1/30 s.
  ASSERT_TRUE(a.summary.display_fps.all.has_value());
  EXPECT_NEAR(a.summary.display_fps.all->min, 30.0, 1e-3);
  EXPECT_NEAR(a.summary.display_fps.all->max, 30.0, 1e-3);
}

// The true wrist joints are off the measured ones by up to wrist_offset_deg each: even with the
// true hand-eye the kinematics then misplace the jaws slightly, and the prediction's overlap stays
// at the issue's >= 0.95.
TEST(LockstepPipeline, WristOffsetsMoveTheTrueToolsSlightly) {
  PipelineOptions o = shortRun();
  o.wrist_offset_deg = 2.0;
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.summary.kinematics_only_tip_error.all.has_value());
  EXPECT_GT(r.summary.kinematics_only_tip_error.all->max, 1e-5);
  // Up to 2 degrees on the wrist pitch and yaw over the 9 mm wrist-to-tip distances: under 1 mm.
  EXPECT_LT(r.summary.kinematics_only_tip_error.all->max, 1e-3);
  ASSERT_TRUE(r.summary.prediction_iou.all.has_value());
  EXPECT_GE(r.summary.prediction_iou.all->mean, 0.95);
  EXPECT_LT(r.summary.prediction_iou.all->mean, 1.0);
  // Drawn from the seed, within the bound, not all equal.
  const auto offsets = [](std::uint64_t seed) {
    ScenarioOptions so;
    so.seed = seed;
    so.wrist_offset_deg = 2.0;
    so.calibration = sarpd::davinciCalibrationFile();
    const Scenario s = makeScenario(so);
    return std::pair{s.world.arms[0].wrist_offset_rad, s.world.arms[1].wrist_offset_rad};
  };
  const auto [a0, a1] = offsets(1);
  EXPECT_EQ(offsets(1).first, a0);
  EXPECT_NE(offsets(2).first, a0);
  EXPECT_NE(a0, a1);
  for (const double v : {a0[0], a0[1], a0[2], a1[0], a1[1], a1[2]}) {
    EXPECT_LE(std::abs(v), 2.0 * 3.14159265358979 / 180.0);
    EXPECT_NE(v, 0.0);
  }
}

// The realistic world (issue 29), with the true hand-eye and no tracker: the slave trails its
// setpoints by tens of milliseconds, the robot's kinematics and the lens are not the console's,
// so even a perfect hand-eye leaves the prediction and the kinematics off, by about a millimetre.
// The nominal world, the same run: exact, and world.* says so.
TEST(LockstepPipeline, TheRealisticWorldIsNotTheConsolesTwin) {
  PipelineOptions o = shortRun();
  o.duration_s = 4.0;
  o.image_width = 360;  // half the calibration's: the world's figures, faster under ASan
  o.image_height = 288;
  o.world.kind = WorldKind::kRealistic;
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.run.world.has_value());
  const WorldInfo& w = *r.run.world;
  EXPECT_EQ(w.name, "realistic");
  EXPECT_EQ(w.seed, o.seed);
  ASSERT_TRUE(w.slave_lag && w.joint_tracking_error_rms && w.kinematic_tip_error_rms &&
              w.lens_reprojection_shift_px);
  EXPECT_GT(*w.slave_lag, 0.010);
  EXPECT_LT(*w.slave_lag, 0.080);
  EXPECT_GT(*w.joint_tracking_error_rms, 1e-4);
  EXPECT_GT(*w.kinematic_tip_error_rms, 0.2e-3);
  EXPECT_LT(*w.kinematic_tip_error_rms, 8e-3);
  EXPECT_GT(*w.lens_reprojection_shift_px, 0.05);
  ASSERT_TRUE(r.summary.prediction_tip_error.all && r.summary.kinematics_only_tip_error.all);
  EXPECT_GT(r.summary.prediction_tip_error.all->mean, 0.1e-3) << "prediction no longer exact";
  EXPECT_GT(r.summary.kinematics_only_tip_error.all->mean, 0.2e-3);
  ASSERT_TRUE(r.summary.prediction_iou.all.has_value());
  EXPECT_GT(r.summary.prediction_iou.all->mean, 0.7);
  std::printf("realistic: lens shift %.3f px, prediction IoU %.3f\n", *w.lens_reprojection_shift_px,
              r.summary.prediction_iou.all->mean);

  o.world.kind = WorldKind::kNominal;
  const PipelineResult n = runLockstep(o);
  ASSERT_TRUE(n.run.world.has_value());
  EXPECT_EQ(n.run.world->name, "nominal");
  EXPECT_FALSE(n.run.world->slave_lag.has_value()) << "the nominal robot sends no setpoints";
  ASSERT_TRUE(n.run.world->lens_reprojection_shift_px.has_value());
  EXPECT_EQ(*n.run.world->lens_reprojection_shift_px, 0.0);
  EXPECT_LT(n.summary.prediction_tip_error.all->max, 1e-9);
  const nlohmann::json j = metricsJson(r.summary, r.run);
  EXPECT_EQ(j["world"]["name"], "realistic");
  EXPECT_NEAR(j["world"]["slave_lag_ms"].get<double>(), 1e3 * *w.slave_lag, 1e-6);
  EXPECT_TRUE(metricsJson(n.summary, n.run)["world"]["slave_lag_ms"].is_null());
}

// --predictor dynamic in the realistic world: the model of each joint's response, learnt from the
// delayed (setpoint, measured) pairs, finds the slave's lag and predicts the joints the robot
// measures closer than the setpoint does (the predictor's own error, prediction.joint_tip_error).
// In the nominal world the slave is at its setpoint, and the setpoint predictor is exact there.
TEST(LockstepPipeline, TheDynamicPredictorLearnsTheSlavesLagAndPredictsItsJoints) {
  PipelineOptions o = shortRun();
  o.duration_s = 8.0;
  o.warmup_s = 4.0;  // after the fit is usable
  // What is checked here is the joints' (no tracker): small images give the same figures faster.
  o.image_width = 180;
  o.image_height = 144;
  o.world.kind = WorldKind::kRealistic;
  o.seed = 7;
  const PipelineResult setpoint = runLockstep(o);
  o.predictor = teleop::PredictorModel::kDynamic;
  const PipelineResult dynamic = runLockstep(o);
  ASSERT_TRUE(setpoint.summary.prediction_joint_tip_error.all &&
              dynamic.summary.prediction_joint_tip_error.all);
  const double e_setpoint = setpoint.summary.prediction_joint_tip_error.all->mean;
  const double e_dynamic = dynamic.summary.prediction_joint_tip_error.all->mean;
  EXPECT_GT(e_setpoint, 0.2e-3) << "the realistic slave lags: the setpoint is off";
  EXPECT_LT(e_dynamic, 0.7 * e_setpoint);
  EXPECT_TRUE(setpoint.run.predictor_fit.empty());
  ASSERT_EQ(dynamic.run.predictor_fit.size(), 2U);
  ASSERT_TRUE(dynamic.run.world && dynamic.run.world->slave_lag);
  for (const PredictorToolInfo& fit : dynamic.run.predictor_fit) {
    EXPECT_EQ(fit.joints_usable, 6U);
    EXPECT_GT(fit.dynamic_share, 0.3);
    ASSERT_TRUE(fit.lag_ms);
    // Tens of milliseconds, as the world's (the world meter's best-aligning shift weighs the
    // joints that move most; the model's lag is the mean of each joint's low-frequency delay,
    // so the two agree only roughly).
    EXPECT_GT(*fit.lag_ms, 0.4 * 1e3 * *dynamic.run.world->slave_lag);
    EXPECT_LT(*fit.lag_ms, 1.6 * 1e3 * *dynamic.run.world->slave_lag);
  }
  const nlohmann::json j = metricsJson(dynamic.summary, dynamic.run);
  EXPECT_EQ(j["prediction"]["predictor"], "dynamic");
  EXPECT_EQ(j["prediction"]["dynamic"]["per_tool"]["PSM1"]["joints_usable"], 6);
  EXPECT_EQ(metricsJson(setpoint.summary, setpoint.run)["prediction"]["predictor"], "setpoint");
  std::printf("joint tip error: setpoint %.3f mm, dynamic %.3f mm; lag %.1f ms (world %.1f ms)\n",
              1e3 * e_setpoint, 1e3 * e_dynamic, *dynamic.run.predictor_fit[0].lag_ms,
              1e3 * *dynamic.run.world->slave_lag);

  o.world.kind = WorldKind::kNominal;
  o.predictor = teleop::PredictorModel::kSetpoint;
  const PipelineResult nominal = runLockstep(o);
  ASSERT_TRUE(nominal.summary.prediction_joint_tip_error.all);
  EXPECT_LT(nominal.summary.prediction_joint_tip_error.all->max, 1e-9);
}

// The README's headline, on a held-out seed (never tuned on) and a shorter run: the realistic
// world with its drawn look, d = 1 s, calibration 8 mm / 4 deg, tracking on, the dynamic
// predictor. Tolerances: the acceptance bounds for the tracking and the IoU, and status
// honesty; the prediction's tip error 15 % above the 1.52 mm measured here when it was set
// (1.58 mm since the region search, 2026-12-24; 10 s weigh the first seconds' convergence three
// times as much as the 30 s headline, where this seed gives 0.76 mm: docs/metrics.md).
// scripts/evaluate.sh measures the 30 s figures.
TEST(LockstepPipeline, TheHeadlineHoldsOnAHeldOutSeedInTheRealisticWorld) {
  PipelineOptions o;
  o.delay_s = 1.0;
  o.duration_s = 10.0;
  o.seed = 1002;
  o.world.kind = WorldKind::kRealistic;
  o.predictor = teleop::PredictorModel::kDynamic;
  o.calibration = sarpd::davinciCalibrationFile();
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.summary.tracking_tip_error.all && r.summary.prediction_iou.all &&
              r.summary.prediction_tip_error.all && r.summary.kinematics_only_tip_error.all &&
              r.summary.wrong_lock_share);
  EXPECT_LT(r.summary.tracking_tip_error.all->mean, 1.5e-3);
  EXPECT_GT(r.summary.prediction_iou.all->mean, 0.85);
  EXPECT_LT(r.summary.prediction_tip_error.all->mean, 1.75e-3);
  EXPECT_LE(*r.summary.wrong_lock_share, 0.02);
  EXPECT_GT(r.summary.kinematics_only_tip_error.all->mean, 5e-3) << "the calibration is off";
  std::printf(
      "seed 1002, 10 s: tracking %.2f mm, prediction IoU %.3f, tip %.2f mm, wrong locks %.3f\n",
      1e3 * r.summary.tracking_tip_error.all->mean, r.summary.prediction_iou.all->mean,
      1e3 * r.summary.prediction_tip_error.all->mean, *r.summary.wrong_lock_share);
}

// metrics.json is the same text for the same seed (nothing from the wall clock is in it), and
// another seed (other hand-eye error directions, operator variation) changes it.
TEST(LockstepPipeline, SameSeedSameMetricsJsonOtherSeedDiffers) {
  PipelineOptions o = shortRun();
  o.duration_s = 1.6;
  o.warmup_s = 0.0;
  o.handeye_error_mm = 8.0;
  o.handeye_error_deg = 4.0;
  // Sameness does not need the full image, and three runs take long under ASan.
  o.image_width = 180;
  o.image_height = 144;
  const auto text = [](const PipelineResult& r) { return metricsJson(r.summary, r.run).dump(2); };
  const PipelineResult a = runLockstep(o);
  const PipelineResult b = runLockstep(o);
  o.seed = 2;
  const PipelineResult c = runLockstep(o);
  EXPECT_EQ(text(a), text(b));
  EXPECT_NE(text(a), text(c));
  // The wall-clock figures went to timing.json, and do differ between the runs.
  EXPECT_EQ(text(a).find("latency"), std::string::npos);
  ASSERT_TRUE(a.summary.render_time.all.has_value());
  EXPECT_GT(a.summary.render_time.all->mean, 0.0);
  EXPECT_GT(a.timing.wall_s, 0.0);
}

// With the default calibrated hand-eye 8 mm / 4 deg off, the calibrated kinematics put the tip
// millimetres away and the predicted silhouette overlaps the true one less.
TEST(LockstepPipeline, HandEyeErrorShowsInKinematicsOnlyTipError) {
  PipelineOptions o = shortRun();
  o.duration_s = 1.5;
  o.warmup_s = 0.0;
  o.handeye_error_mm = 8.0;
  o.handeye_error_deg = 4.0;
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.summary.kinematics_only_tip_error.all.has_value());
  // Never zero; at most the translation plus the rotation times the RCM-to-tip distance (well
  // under 0.2 m).
  EXPECT_GT(r.summary.kinematics_only_tip_error.all->min, 1e-4);
  EXPECT_LT(r.summary.kinematics_only_tip_error.all->max, 8e-3 + 0.2 * 4.0 * 3.14159 / 180.0);
}

// The recorded da Vinci motion through the same loop: both recorded arms, the recording's own
// hand-eye, and with the true hand-eye an exact prediction (the recorded poses are the commands).
TEST(LockstepPipeline, DavinciReplayRunsTheRecordedMotion) {
  PipelineOptions o = shortRun();
  o.scenario = "davinci-replay";
  o.duration_s = 2.0;
  o.warmup_s = 0.0;
  const PipelineResult r = runLockstep(o);
  EXPECT_EQ(r.run.scenario, "davinci-replay");
  ASSERT_EQ(r.run.tool_names.size(), 2u);
  EXPECT_EQ(r.run.tool_names[0], "PSM1");
  EXPECT_EQ(r.frames.size(), 46u);  // (2 - 0.5) s * 30 + 1
  ASSERT_TRUE(r.summary.prediction_iou.all.has_value());
  EXPECT_GE(r.summary.prediction_iou.all->min, 0.99);
  ASSERT_TRUE(r.summary.prediction_tip_error.all.has_value());
  EXPECT_LT(r.summary.prediction_tip_error.all->max, 1e-9);
  // The recorded tools move: the delayed image lags the prediction somewhere.
  EXPECT_GT(r.summary.opacity.all->max, 0.0);
  // Longer than the recording (12.4 s at 30 Hz): the run stops with the recording.
  o.duration_s = 3600.0;
  const PipelineParts parts = makePipelineParts(o);
  EXPECT_EQ(parts.end, teleop::secondsToNs(372.0 / 30.0));
}

}  // namespace
}  // namespace sarpd::sim

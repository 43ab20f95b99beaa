// The console (console.hpp) on synthetic frames, headless: what it sends, what it shows and what
// it says, for the situations a real console meets: arms waiting for their joints, refused frames
// and inputs, a stale video, a robot off its prediction, an arm the robot does not take commands
// for, a hand-eye from another machine, and the tracker's status on every arm.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/console/console.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/testing/stereo_scene.hpp>

namespace sarpd::console {
namespace {

using geometry::Pose;
using geometry::Vec3;

constexpr TimeNs kMs = 1'000'000;
const kinematics::PsmJoints kQ1{0.1, -0.1, 0.12, 0.3, 0.2, -0.1};
const kinematics::PsmJoints kQ2{-0.1, 0.1, 0.12, -0.3, -0.2, 0.1};

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(
      sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
}

/// Two arms 8 cm in front of the camera; known starts or none.
ConsoleConfig config(bool known_starts, bool tracking = false) {
  ConsoleConfig c;
  c.rig = davinciRig();
  c.options.delay_s = 1.0;
  c.options.tracking = tracking;
  for (const auto& [name, q, x] : {std::tuple{"PSM1", kQ1, 0.01}, std::tuple{"PSM2", kQ2, -0.01}}) {
    ConsoleArm arm;
    arm.name = name;
    const kinematics::Psm psm = arm.psm();
    const Pose T_base_tip = psm.tipPose(q);
    // The base placed so that the tip is at (x, 0, 8 cm) in the camera.
    arm.T_cam_base_calibrated = Pose::Identity();
    arm.T_cam_base_calibrated.translation() = Vec3(x, 0.0, 0.08) - T_base_tip.translation();
    if (known_starts) arm.start = ArmStart{.q = q, .jaw = 0.3, .T_base_tip = T_base_tip};
    c.arms.push_back(arm);
  }
  return c;
}

DelayedFrame frame(std::uint64_t index, TimeNs stamp, const kinematics::PsmJoints& q1,
                   const kinematics::PsmJoints& q2, int grey = 120) {
  const camera::StereoRig rig = davinciRig();
  DelayedFrame f;
  f.index = index;
  f.stamp = stamp;
  f.left = cv::Mat(rig.left.height, rig.left.width, CV_8UC3, cv::Scalar::all(grey));
  f.right = cv::Mat(rig.right.height, rig.right.width, CV_8UC3, cv::Scalar::all(grey));
  // A pixel of difference each frame, as a live sensor's noise (not a frozen capture).
  f.left.at<cv::Vec3b>(0, static_cast<int>(index % 100)) = cv::Vec3b(0, 0, 0);
  f.q = {q1, q2};
  f.jaw = {0.3, 0.3};
  return f;
}

teleop::MasterSample sample(TimeNs t, double x_m) {
  teleop::MasterSample s;
  s.stamp = t;
  s.T_display_master.translation() = Vec3(x_m, 0.0, 0.3);
  return s;
}

class ConsoleTest : public ::testing::Test {
 protected:
  render::GlContext context_{{.width = 16, .height = 16}};
};

TEST_F(ConsoleTest, ItShowsTheDelayedFrameWithThePredictionOverIt) {
  Console c(config(true));
  EXPECT_FALSE(c.hasFrame());
  EXPECT_THROW((void)c.display(0), Error);
  for (std::size_t a = 0; a < 2; ++a)
    ASSERT_TRUE(c.master(a, sample(10 * kMs, 0.0)).target);
  // The master moved 50 mm: the prediction is 10 mm away from the joints the frame shows.
  for (std::size_t a = 0; a < 2; ++a)
    ASSERT_TRUE(c.master(a, sample(20 * kMs, 0.05)).target);
  EXPECT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  EXPECT_TRUE(c.hasNewFrame());
  const DisplayRecord& r = c.display(510 * kMs);
  EXPECT_FALSE(c.hasNewFrame());
  EXPECT_EQ(r.frame_index, 1U);
  EXPECT_FALSE(r.repeated);
  EXPECT_FALSE(r.stale);
  EXPECT_FALSE(r.display_fps);
  ASSERT_EQ(r.tools.size(), 2U);
  for (const ToolShown& t : r.tools) {
    EXPECT_EQ(t.overlay, OverlayState::kShown);
    EXPECT_EQ(t.source, HandEyeSource::kCalibration);
    EXPECT_FALSE(t.tracking);
    ASSERT_TRUE(t.opacity);
    EXPECT_NEAR(*t.opacity, teleop::opacity(0.010), 1e-6);  // eq. 7-8 on the 10 mm
    EXPECT_NEAR(
        (t.fk_predicted.T_base_tip().translation() - t.T_base_tip_shown.translation()).norm(),
        0.010, 1e-6);
    EXPECT_EQ(t.uncertainty, Uncertainty::kNone);
  }
  const cv::Mat both = c.readSideBySide();
  EXPECT_EQ(both.cols, 2 * 720);
  EXPECT_EQ(both.rows, 576);
  // The prediction is drawn: the image is no longer the flat grey it came as.
  cv::Mat grey;
  cv::cvtColor(c.readEye(render::Eye::kLeft), grey, cv::COLOR_BGR2GRAY);
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(grey(cv::Rect(0, 100, 720, 476)), &lo, &hi);
  EXPECT_GT(hi - lo, 20.0);
  // Shown again without a new frame: repeated, and the display rate is measured.
  const DisplayRecord& again = c.display(543 * kMs);
  EXPECT_TRUE(again.repeated);
  ASSERT_TRUE(again.display_fps);
  EXPECT_NEAR(*again.display_fps, 1e9 / (33.0 * kMs), 1e-6);
}

TEST_F(ConsoleTest, ArmsWithoutAStartWaitForTheirJointsAndSayWhenTheyStart) {
  Console c(config(false));
  EXPECT_FALSE(c.started(0));
  const ArmCommand before = c.master(0, sample(10 * kMs, 0.0));
  EXPECT_FALSE(before.target);
  EXPECT_EQ(before.status, CommandStatus::kWaitingForJoints);
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  EXPECT_TRUE(c.started(0));
  EXPECT_TRUE(c.started(1));
  std::vector<ConsoleEvent> events = c.takeEvents();
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].kind, ConsoleEventKind::kArmStarted);
  EXPECT_EQ(events[0].arm, 0U);
  EXPECT_TRUE(c.takeEvents().empty());
  const ArmCommand after = c.master(0, sample(520 * kMs, 0.0));
  ASSERT_TRUE(after.target);
  EXPECT_TRUE(after.target->T_base_tip.isApprox(c.config().arms[0].psm().tipPose(kQ1), 1e-12));
  // A restart of the robot side: both wait again, and nothing is drawn for them.
  c.resync();
  EXPECT_FALSE(c.started(1));
  ASSERT_EQ(c.receive(frame(2, 100 * kMs, kQ1, kQ2), 600 * kMs), FrameRejection::kNone);
  EXPECT_TRUE(c.started(1));
}

TEST_F(ConsoleTest, ARejectedFrameIsCountedSaidAndNeverShown) {
  Console c(config(true));
  ASSERT_EQ(c.receive(frame(1, 100 * kMs, kQ1, kQ2), 600 * kMs), FrameRejection::kNone);
  (void)c.display(600 * kMs);
  (void)c.takeEvents();
  EXPECT_EQ(c.receive(frame(2, 133 * kMs, kQ1, kQ2, 0), 633 * kMs), FrameRejection::kBlack);
  DelayedFrame nan = frame(3, 166 * kMs, kQ1, kQ2);
  nan.q[1][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.receive(nan, 666 * kMs), FrameRejection::kNonFiniteJoints);
  EXPECT_EQ(c.receive(frame(4, 50 * kMs, kQ1, kQ2), 670 * kMs), FrameRejection::kNotNewer);
  EXPECT_FALSE(c.hasNewFrame());
  EXPECT_EQ(c.shownFrame().index, 1U);
  const RejectedInputs r = c.rejections();
  EXPECT_EQ(r.frames[static_cast<std::size_t>(FrameRejection::kBlack)], 1U);
  EXPECT_EQ(r.frames[static_cast<std::size_t>(FrameRejection::kNonFiniteJoints)], 1U);
  EXPECT_EQ(r.frames[static_cast<std::size_t>(FrameRejection::kNotNewer)], 1U);
  EXPECT_EQ(r.total(), 3U);
  const std::vector<ConsoleEvent> events = c.takeEvents();
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].kind, ConsoleEventKind::kFrameRejected);
  EXPECT_NE(events[0].text.find("black"), std::string::npos);
  // The display goes on with the last good frame.
  EXPECT_EQ(c.display(700 * kMs).frame_index, 1U);
}

TEST_F(ConsoleTest, AnOldFrameIsStaleAndEveryOverlayUncertain) {
  Console c(config(true));
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  EXPECT_FALSE(c.display(590 * kMs).stale);  // d/2 + 90 ms: within the 100 ms
  const DisplayRecord& r = c.display(700 * kMs);
  EXPECT_TRUE(r.stale);
  for (const ToolShown& t : r.tools)
    EXPECT_EQ(t.uncertainty, Uncertainty::kVideoStale);
}

TEST_F(ConsoleTest, ARobotOffItsPredictionMakesThatArmUncertain) {
  Console c(config(true));
  // What was predicted for t = 0 (the start) against a frame whose PSM2 is 20 mm further in.
  for (std::size_t a = 0; a < 2; ++a)
    ASSERT_TRUE(c.master(a, sample(0, 0.0)).target);
  kinematics::PsmJoints deeper = kQ2;
  deeper[2] += 0.02;
  ASSERT_EQ(c.receive(frame(1, 500 * kMs, kQ1, deeper), 1000 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = c.display(1000 * kMs);
  EXPECT_EQ(r.tools[0].uncertainty, Uncertainty::kNone);
  EXPECT_EQ(r.tools[1].uncertainty, Uncertainty::kOffPrediction);
}

TEST_F(ConsoleTest, AnArmTheRobotDoesNotTakeCommandsForGetsNoneAndTheHudSaysSo) {
  Console c(config(true));
  c.setArmState(1, {.state = OperatingState::kFault, .homed = true}, 5 * kMs);
  EXPECT_TRUE(c.master(0, sample(10 * kMs, 0.0)).target);
  const ArmCommand none = c.master(1, sample(10 * kMs, 0.0));
  EXPECT_FALSE(none.target);
  EXPECT_EQ(none.status, CommandStatus::kArmNotReady);
  const std::vector<ConsoleEvent> events = c.takeEvents();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, ConsoleEventKind::kArmNotReady);
  EXPECT_NE(events[0].text.find("FAULT"), std::string::npos);
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = c.display(500 * kMs);
  EXPECT_EQ(r.tools[1].overlay, OverlayState::kWaitingForJoints);
  EXPECT_EQ(r.tools[1].state.state, OperatingState::kFault);
  // Enabled again: it follows from the next frame's joints.
  c.setArmState(1, {.state = OperatingState::kEnabled, .homed = true}, 510 * kMs);
  EXPECT_EQ(c.takeEvents().at(0).kind, ConsoleEventKind::kArmReady);
  ASSERT_EQ(c.receive(frame(2, 33 * kMs, kQ1, kQ2), 533 * kMs), FrameRejection::kNone);
  EXPECT_TRUE(c.master(1, sample(540 * kMs, 0.0)).target);
}

TEST_F(ConsoleTest, AHandEyeFromElsewhereIsDrawnWithWhenTheConsoleDoesNotTrack) {
  Console c(config(true));
  Pose T = c.config().arms[0].T_cam_base_calibrated;
  T.translation().x() += 0.002;
  c.setHandEye(0, T, "sarpd_tracker");
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = c.display(500 * kMs);
  EXPECT_EQ(r.tools[0].source, HandEyeSource::kExternal);
  EXPECT_TRUE(r.tools[0].T_cam_base.isApprox(T));
  EXPECT_EQ(r.tools[1].source, HandEyeSource::kCalibration);
}

TEST_F(ConsoleTest, TheTrackersStatusIsEveryArmsAndANewStatusIsSaid) {
  Console c(config(true, true));
  ASSERT_TRUE(c.tracking());
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = c.display(500 * kMs);
  for (const ToolShown& t : r.tools) {
    ASSERT_TRUE(t.tracking);
    // A flat grey image shows no tool: the tracker is not tracking, and the overlay says so.
    EXPECT_NE(*t.tracking, tracking::TrackStatus::kTracking);
    EXPECT_EQ(t.uncertainty, Uncertainty::kNotTracking);
  }
  std::size_t changed = 0;
  for (const ConsoleEvent& e : c.takeEvents())
    changed += e.kind == ConsoleEventKind::kTrackingChanged ? 1 : 0;
  EXPECT_EQ(changed, 2U);
  // Off from the panel: the calibration is drawn, and no status is reported.
  c.setTracking(false);
  const DisplayRecord& off = c.display(533 * kMs);
  EXPECT_FALSE(off.tools[0].tracking);
  EXPECT_EQ(off.tools[0].source, HandEyeSource::kCalibration);
}

TEST_F(ConsoleTest, ThePredictionOffShowsTheImagesOnly) {
  Console c(config(true));
  c.setPrediction(false);
  ASSERT_EQ(c.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = c.display(500 * kMs);
  EXPECT_FALSE(r.prediction);
  EXPECT_EQ(r.tools[0].overlay, OverlayState::kPredictionOff);
  EXPECT_FALSE(r.tools[0].opacity);
  EXPECT_THROW(c.setDelay(-1.0), Error);
  EXPECT_NO_THROW(c.setDelay(0.4));
  EXPECT_DOUBLE_EQ(c.options().delay_s, 0.4);
}

}  // namespace
}  // namespace sarpd::console

namespace sarpd::console {
namespace {

// Issue 31: with ConsoleOptions::tissue on, each display measures the delayed pair's depth where
// the predicted tools are and says how much of each is behind tissue.
TEST_F(ConsoleTest, ItSaysWhichPredictedToolIsBehindTissue) {
  ConsoleConfig c = config(true);
  c.options.tissue.enabled = true;
  Console console(c);
  // A board 12 cm away and tissue 5 cm away over the left half of the view: PSM2's tip
  // (x = -1 cm at 8 cm) is under it, PSM1's (x = +1 cm) is not.
  const sarpd::testing::StereoScene stereo(davinciRig());
  auto [left, right] = stereo.images({{0.12}, {0.05, 0.0}});
  DelayedFrame f = frame(1, 0, kQ1, kQ2);
  f.left = left;
  f.right = right;
  ASSERT_EQ(console.receive(f, 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = console.display(510 * kMs);
  EXPECT_EQ(r.tissue_depth, TissueDepthStatus::kMeasured);
  EXPECT_GT(r.tissue_valid_share, 0.5);
  EXPECT_DOUBLE_EQ(r.tissue_scale, 0.5);
  ASSERT_TRUE(r.tools[0].behind_tissue_share);
  ASSERT_TRUE(r.tools[1].behind_tissue_share);
  EXPECT_GT(*r.tools[1].behind_tissue_share, 0.1);
  EXPECT_GT(*r.tools[1].behind_tissue_share, *r.tools[0].behind_tissue_share + 0.1);
  EXPECT_EQ(r.tools[1].behind_tissue_mask.size(), cv::Size(360, 288));

  // A pair with nothing to match: a status, the tools drawn on top.
  ASSERT_EQ(console.receive(frame(2, 40 * kMs, kQ1, kQ2), 540 * kMs), FrameRejection::kNone);
  const DisplayRecord& flat = console.display(550 * kMs);
  EXPECT_EQ(flat.tissue_depth, TissueDepthStatus::kNoValidPixels);
  EXPECT_FALSE(flat.tools[0].behind_tissue_share);
}

TEST_F(ConsoleTest, WithoutTissueDepthNothingIsJudged) {
  Console console(config(true));
  ASSERT_EQ(console.receive(frame(1, 0, kQ1, kQ2), 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& r = console.display(510 * kMs);
  EXPECT_EQ(r.tissue_depth, TissueDepthStatus::kOff);
  EXPECT_FALSE(r.tools[0].behind_tissue_share);
}

// A moving endoscope (issue 31): the frame's ECM joints give its camera, the last camera command
// the predicted one; the tools are drawn from it, over the delayed pair warped to it. A frame
// without the ECM's joints keeps the last good camera; a camera command past the tools is
// refused and the delayed view shown; --view delayed draws in the frame's camera.
TEST_F(ConsoleTest, AMovingCameraIsDrawnFromThePredictedCameraAndItsBadInputSaid) {
  ConsoleConfig c = config(true);
  c.ecm =
      ConsoleEcm{kinematics::builtinEcm("ECM-Classic"), Pose::Identity(), {0.0, 0.0, 0.05, 0.0}};
  Console console(c);
  const sarpd::testing::StereoScene stereo(davinciRig());
  auto [left, right] = stereo.images({{0.12}});
  DelayedFrame f = frame(1, 0, kQ1, kQ2);
  f.left = left;
  f.right = right;
  f.q_ecm = kinematics::EcmJoints{0.0, 0.0, 0.05, 0.0};
  // No command yet: the frame's own camera.
  ASSERT_EQ(console.receive(f, 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& still = console.display(510 * kMs);
  EXPECT_EQ(still.camera.frame, FrameCameraStatus::kMeasured);
  EXPECT_EQ(still.camera.view, ViewStatus::kDelayed);
  EXPECT_TRUE(still.tools[0].T_cam_base_drawn.isApprox(still.tools[0].T_cam_base, 1e-12));
  // The camera commanded 4 degrees of yaw away: drawn from there, the view warped.
  const kinematics::EcmJoints turned{4.0 * M_PI / 180.0, 0.0, 0.05, 0.0};
  ASSERT_TRUE(console.camera(turned, 520 * kMs));
  f.index = 2;
  f.stamp = 40 * kMs;
  ASSERT_EQ(console.receive(f, 540 * kMs), FrameRejection::kNone);
  const DisplayRecord& moved = console.display(550 * kMs);
  EXPECT_EQ(moved.camera.view, ViewStatus::kPredicted);
  EXPECT_NEAR(moved.camera.ahead_rad, 4.0 * M_PI / 180.0, 1e-6);
  ASSERT_TRUE(moved.camera.depth);
  EXPECT_EQ(*moved.camera.depth, ViewDepthStatus::kMeasured);
  EXPECT_GT(moved.camera.no_data_share, 0.0);
  const EcmViewpoint viewpoint(*c.ecm);
  const Pose T_view_frame = viewpoint.cameraFromReference(turned);
  EXPECT_TRUE(
      moved.tools[0].T_cam_base_drawn.isApprox(T_view_frame * moved.tools[0].T_cam_base, 1e-9));
  // A frame without the ECM's joints: the last good camera, said.
  f.index = 3;
  f.stamp = 80 * kMs;
  f.q_ecm.reset();
  ASSERT_EQ(console.receive(f, 580 * kMs), FrameRejection::kNone);
  const DisplayRecord& missing = console.display(590 * kMs);
  EXPECT_EQ(missing.camera.frame, FrameCameraStatus::kJointsMissing);
  EXPECT_EQ(missing.camera.view, ViewStatus::kPredicted);
  // A camera command with NaN is refused; one 4 cm deeper would put the camera past the tools
  // (8 cm away): the delayed view instead.
  EXPECT_FALSE(console.camera({std::nan(""), 0.0, 0.05, 0.0}, 600 * kMs));
  EXPECT_EQ(console.rejections().camera_commands, 1U);
  ASSERT_TRUE(console.camera({0.0, 0.0, 0.125, 0.0}, 610 * kMs));
  f.index = 4;
  f.stamp = 120 * kMs;
  f.q_ecm = kinematics::EcmJoints{0.0, 0.0, 0.05, 0.0};
  ASSERT_EQ(console.receive(f, 620 * kMs), FrameRejection::kNone);
  const DisplayRecord& behind = console.display(630 * kMs);
  EXPECT_EQ(behind.camera.view, ViewStatus::kBehindTools);
  EXPECT_TRUE(behind.tools[0].T_cam_base_drawn.isApprox(behind.tools[0].T_cam_base, 1e-12));

  // The paper's view: the tools in the frame's camera, however far the camera is commanded.
  c.options.camera.view = CameraView::kDelayed;
  Console paper(c);
  ASSERT_TRUE(paper.camera(turned, 0));
  f.index = 1;
  f.stamp = 0;
  ASSERT_EQ(paper.receive(f, 500 * kMs), FrameRejection::kNone);
  const DisplayRecord& delayed = paper.display(510 * kMs);
  EXPECT_EQ(delayed.camera.view, ViewStatus::kDelayed);
  EXPECT_NEAR(delayed.camera.ahead_rad, 4.0 * M_PI / 180.0, 1e-6);
  EXPECT_TRUE(delayed.tools[0].T_cam_base_drawn.isApprox(delayed.tools[0].T_cam_base, 1e-12));
  // A console without an ECM takes no camera command.
  Console fixed(config(true));
  EXPECT_THROW((void)fixed.camera(turned, 0), Error);
}

// With --predictor dynamic the predicted camera is where the lagging ECM will be, learnt from the
// frames' ECM (setpoint, measured) pairs: after a few camera moves the tools are drawn from the
// model's joints, nearer the camera the ECM will really have than the command's.
TEST_F(ConsoleTest, TheDynamicPredictorPredictsTheEcmsLag) {
  ConsoleConfig c = config(true);
  c.options.predictor.model = teleop::PredictorModel::kDynamic;
  c.ecm =
      ConsoleEcm{kinematics::builtinEcm("ECM-Classic"), Pose::Identity(), {0.0, 0.0, 0.05, 0.0}};
  Console console(c);
  // The operator's camera control: a minimum-jerk yaw of 6 degrees every 2 s, 1.2 s long.
  const auto yawAt = [](double t) {
    const double s = std::min(1.0, std::fmod(t, 2.0) / 1.2);
    const double from = static_cast<int>(t / 2.0) % 2 == 0 ? -0.05 : 0.05;
    return from - 2.0 * from * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  };
  // The ECM's yaw follows its setpoint through a 30 ms lag (1 kHz), which the console does not
  // know; commands at 100 Hz, frames at 30 Hz, each arriving a second after the commands it
  // answers (the round trip), the display at the end, in the middle of a move.
  double u = yawAt(0.0);
  double y = u;
  const TimeNs end = 10'600 * kMs;
  std::uint64_t index = 1;
  TimeNs next_frame = 33 * kMs;
  std::deque<std::pair<double, double>> in_flight;  // (u, y) of the frames a second old
  DelayedFrame f = frame(0, 0, kQ1, kQ2);
  for (TimeNs t = 0; t <= end; t += kMs) {
    if (t % (10 * kMs) == 0) {
      u = yawAt(1e-9 * static_cast<double>(t));
      ASSERT_TRUE(console.camera({u, 0.0, 0.05, 0.0}, t));
    }
    y += (u - y) / 30.0;
    if (t < next_frame) continue;
    next_frame += 33'333'333;
    in_flight.emplace_back(u, y);
    if (in_flight.size() <= 30) continue;
    const auto [u_then, y_then] = in_flight.front();
    in_flight.pop_front();
    f.index = index++;
    f.stamp = t - 1000 * kMs;
    f.left.at<cv::Vec3b>(0, static_cast<int>(f.index % 100)) =
        cv::Vec3b(0, 0, static_cast<std::uint8_t>(f.index % 255));
    f.q_ecm = kinematics::EcmJoints{y_then, 0.0, 0.05, 0.0};
    f.q_ecm_setpoint = kinematics::EcmJoints{u_then, 0.0, 0.05, 0.0};
    ASSERT_EQ(console.receive(f, t), FrameRejection::kNone);
  }
  const DisplayRecord& shown = console.display(end + kMs);
  ASSERT_EQ(shown.camera.view, ViewStatus::kPredicted);
  EXPECT_EQ(shown.camera.predictor_model, teleop::PredictorModel::kDynamic);
  ASSERT_TRUE(shown.camera.response.has_value());
  EXPECT_EQ(shown.camera.response->joints_usable, 1U);  // the yaw: the others never moved
  // Where the tools would be drawn from the command, and from the camera the ECM will have.
  const EcmViewpoint viewpoint(*c.ecm);
  const Pose& T_camref_base = c.arms[0].T_cam_base_calibrated;
  const Vec3 p_drawn = shown.tools[0].T_cam_base_drawn.translation();
  const Vec3 p_command =
      (viewpoint.cameraFromReference({u, 0.0, 0.05, 0.0}) * T_camref_base).translation();
  const Vec3 p_true =
      (viewpoint.cameraFromReference({y, 0.0, 0.05, 0.0}) * T_camref_base).translation();
  EXPECT_GT((p_command - p_true).norm(), 1e-4);  // the lag shows
  EXPECT_LT((p_drawn - p_true).norm(), 0.3 * (p_command - p_true).norm());
}

}  // namespace
}  // namespace sarpd::console

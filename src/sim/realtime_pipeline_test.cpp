#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/sim/realtime_pipeline.hpp>

namespace sarpd::sim {
namespace {

// A short real-time run: frames are displayed and the metrics are sane. How many frames and how
// good the prediction is depend on the machine (the robot skips frames it is late for), so only
// what holds on any machine is checked.
TEST(RealtimePipeline, ShortRunDisplaysFramesWithSaneMetrics) {
  PipelineOptions o;
  o.delay_s = 0.5;
  // Long enough for two displays under ThreadSanitizer, where one takes up to a second.
  o.duration_s = 4.0;
  o.warmup_s = 0.0;
  o.calibration = sarpd::davinciCalibrationFile();
  int video_frames = 0;
  const PipelineResult r = runRealtime(o, [&](const cv::Mat& frame, double progress) {
    ++video_frames;
    EXPECT_FALSE(frame.empty());
    EXPECT_GE(progress, 0.0);
    EXPECT_LE(progress, 1.0);
  });
  EXPECT_EQ(r.timing.mode, "realtime");
  ASSERT_GE(r.frames.size(), 2u);
  EXPECT_EQ(video_frames, static_cast<int>(r.frames.size()));
  // The robot's first frame is taken at t >= 0 and arrives d/2 later: none is shown before.
  EXPECT_GE(r.frames.front().t, teleop::secondsToNs(0.25));
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    EXPECT_GT(r.frames[i].t, r.frames[i - 1].t);
    ASSERT_TRUE(r.frames[i].display_fps.has_value());
    EXPECT_GT(*r.frames[i].display_fps, 0.0);
  }
  // The wall clock is measured in real time: the latency of each new frame displayed (a frame
  // shown again when the robot was late has none).
  ASSERT_TRUE(r.summary.display_latency.all.has_value());
  const auto fresh = static_cast<std::size_t>(std::count_if(
      r.frames.begin(), r.frames.end(), [](const FrameMetrics& f) { return !f.repeated; }));
  EXPECT_EQ(r.summary.display_latency.all->count, fresh);
  EXPECT_GE(r.summary.display_latency.all->min, 0.0);
  // The default hand-eye error shows in the kinematics-only error (8 mm / 4 deg: 5 to 25 mm).
  ASSERT_TRUE(r.summary.kinematics_only_tip_error.all.has_value());
  EXPECT_GT(r.summary.kinematics_only_tip_error.all->min, 5e-3);
  EXPECT_LT(r.summary.kinematics_only_tip_error.all->max, 25e-3);
  if (r.summary.prediction_iou.all) {
    EXPECT_GE(r.summary.prediction_iou.all->min, 0.0);
    EXPECT_LE(r.summary.prediction_iou.all->max, 1.0);
  }
}

// Faults in real time (the tsan preset runs this): the master's NaNs never reach the link, and
// while the link towards the console is down the console keeps displaying the last frame.
TEST(RealtimePipeline, UnderFaultsNoNaNIsSentAndTheDisplayGoesOn) {
  PipelineOptions o;
  o.delay_s = 0.5;
  o.duration_s = 5.0;
  o.warmup_s = 0.0;
  o.tracking = false;
  o.calibration = sarpd::davinciCalibrationFile();
  o.faults.name = "test";
  // Long enough to hold a master sample however slow the console: it samples between displays,
  // and under TSan one display takes up to a second.
  o.faults.master_nan.push_back({0.3, 2.3});
  o.faults.to_console.push_back({.start_s = 0.8, .end_s = 2.8, .outage = true});
  const PipelineResult r = runRealtime(o);
  ASSERT_TRUE(r.faults.has_value());
  EXPECT_EQ(r.faults->nan_in_commands, 0U);
  EXPECT_GT(r.faults->rejected.master_commands, 0U);
  EXPECT_GT(r.faults->to_console.outage_lost, 0U);
  // No frame sent from 0.8 s to 2.8 s reaches the console; those sent before arrive by 1.05 s
  // on a fast machine. The display went on regardless. How often depends on the machine: under
  // ASan on 2 cores a display (with the scoring of its prediction) takes about 0.25 s while the
  // robot renders beside it, under TSan up to a second, so a console that slow may take in a
  // frame sent just before the outage late and show it once as new. What must hold is judged by
  // the shown frame's own stamp: everything on screen inside the outage was taken before it (one
  // sent after it arrives at 3.05 s or later) and is marked stale.
  const TimeNs outage_start = teleop::secondsToNs(0.8);
  std::size_t shown_in_outage = 0;
  for (const FrameMetrics& f : r.frames) {
    const double t = teleop::nsToSeconds(f.t);
    if (t > 1.2 && t < 3.0) {
      ++shown_in_outage;
      EXPECT_LT(f.frame_stamp, outage_start)
          << "frame " << f.frame << " taken at " << teleop::nsToSeconds(f.frame_stamp)
          << " s, in the outage, was shown at " << t << " s";
      EXPECT_TRUE(f.stale) << t;
    }
  }
  EXPECT_GE(shown_in_outage, 2U);
}

}  // namespace
}  // namespace sarpd::sim

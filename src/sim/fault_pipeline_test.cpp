// The pipeline under faults (issue 10), lock-step: the console rejects what it must, never sends
// a NaN, keeps displaying at the frame rate while no good frame comes, marks what it shows as
// stale or uncertain, and is right again soon after each fault.

#include <algorithm>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>

namespace sarpd::sim {
namespace {

PipelineOptions exactRun(double duration_s) {
  PipelineOptions o;
  o.delay_s = 0.5;
  o.duration_s = duration_s;
  o.handeye_error_mm = 0.0;
  o.handeye_error_deg = 0.0;
  o.wrist_offset_deg = 0.0;
  o.tracking = false;  // the calibrated hand-eye is the true one: the IoU measures the faults
  o.calibration = sarpd::davinciCalibrationFile();
  return o;
}

std::size_t count(const std::vector<FrameMetrics>& frames, double from_s, double to_s,
                  bool (*pred)(const FrameMetrics&)) {
  return static_cast<std::size_t>(std::count_if(frames.begin(), frames.end(), [&](const auto& f) {
    const double t = teleop::nsToSeconds(f.t);
    return t >= from_s && t < to_s && pred(f);
  }));
}

TEST(FaultPipeline, WithoutFaultsNoFrameIsShownTwiceAndNothingIsStale) {
  const PipelineResult r = runLockstep(exactRun(2.0));
  EXPECT_FALSE(r.faults.has_value());
  ASSERT_GT(r.frames.size(), 40U);
  for (const FrameMetrics& f : r.frames) {
    EXPECT_FALSE(f.repeated) << f.t;
    EXPECT_FALSE(f.stale) << f.t;
    for (const ToolFrameMetrics& tool : f.tools)
      EXPECT_FALSE(tool.uncertain) << f.t;  // the robot follows the prediction exactly
  }
}

TEST(FaultPipeline, FaultsAreRejectedTheDisplayKeepsItsRateAndEachRecovers) {
  PipelineOptions o = exactRun(8.0);
  FaultSchedule& s = o.faults;
  s.name = "test";
  s.to_robot.push_back({.start_s = 1.0, .end_s = 1.4, .outage = true});
  s.to_console.push_back({.start_s = 1.8, .end_s = 2.6, .outage = true});
  s.to_console.push_back({.start_s = 5.6,
                          .end_s = 6.1,
                          .jitter_s = 0.1,
                          .loss_probability = 0.1,
                          .allow_reordering = true});
  s.camera.push_back({{3.0, 3.2}, CameraFaultKind::kBlack});
  s.camera.push_back({{4.6, 4.8}, CameraFaultKind::kFrozen});  // the arms move then
  s.joint_nan.push_back({3.5, 3.7});
  s.master_nan.push_back({5.2, 5.4});
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.faults.has_value());
  const FaultSummary& f = *r.faults;

  // Nothing rejected reaches the robot: the master's NaNs were replaced by the last good command.
  EXPECT_EQ(f.nan_in_commands, 0U);
  // 0.2 s at 100 Hz, each of the two arms' samples refused.
  EXPECT_NEAR(static_cast<double>(f.rejected.master_commands), 40.0, 2.0);
  const auto frames = [&](FrameRejection k) {
    return static_cast<double>(f.rejected.frames[static_cast<std::size_t>(k)]);
  };
  EXPECT_NEAR(frames(FrameRejection::kBlack), 6.0, 1.0);  // 0.2 s at 30 Hz
  EXPECT_NEAR(frames(FrameRejection::kFrozen), 6.0, 1.0);
  EXPECT_NEAR(frames(FrameRejection::kNonFiniteJoints), 6.0, 1.0);
  // The jittery stretch reorders frames: the late ones are refused, the display never goes back.
  EXPECT_GE(frames(FrameRejection::kNotNewer), 1.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(f.rejected.total()),
                   static_cast<double>(f.rejected.master_commands) +
                       frames(FrameRejection::kBlack) + frames(FrameRejection::kFrozen) +
                       frames(FrameRejection::kNonFiniteJoints) +
                       frames(FrameRejection::kNotNewer));
  for (std::size_t i = 1; i < r.frames.size(); ++i)
    EXPECT_GE(r.frames[i].frame, r.frames[i - 1].frame) << i;
  EXPECT_NEAR(static_cast<double>(f.to_robot.outage_lost), 40.0, 1.0);
  EXPECT_NEAR(static_cast<double>(f.to_console.outage_lost), 24.0, 1.0);

  // The display keeps its rate: from the first frame on, never more than 1.5 periods between
  // two displays, outage or not, and never less than a period between two new frames shown.
  const TimeNs period = teleop::secondsToNs(1.0 / 30.0);
  std::optional<TimeNs> last_new;
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    EXPECT_LE(r.frames[i].t - r.frames[i - 1].t, period + period / 2 + 1) << i;
    if (r.frames[i].repeated) continue;
    if (last_new) {
      EXPECT_GE(r.frames[i].t - *last_new, period - 1000) << i;
    }
    last_new = r.frames[i].t;
  }

  // While no frame comes (the outage towards the console reaches it from 2.05 s to 2.85 s), the
  // last one is shown again, marked stale from 0.1 s on, every tool uncertain.
  const auto repeated_stale = [](const FrameMetrics& m) {
    return m.repeated && m.stale &&
           std::all_of(m.tools.begin(), m.tools.end(), [](const auto& t) { return t.uncertain; });
  };
  const auto any = [](const FrameMetrics&) { return true; };
  EXPECT_EQ(count(r.frames, 2.2, 2.8, repeated_stale), count(r.frames, 2.2, 2.8, any));
  EXPECT_GE(count(r.frames, 2.2, 2.8, any), 17U);
  // The black, frozen and NaN-joint frames were not shown: the last good one was, stale.
  const auto repeated = [](const FrameMetrics& m) { return m.repeated; };
  EXPECT_GE(count(r.frames, 3.25, 3.45, repeated), 5U);
  EXPECT_GE(count(r.frames, 3.75, 3.95, repeated), 5U);
  EXPECT_GE(count(r.frames, 4.9, 5.05, repeated), 4U);
  // While the link towards the robot was down, the frames that came back showed the arms where
  // the prediction had not put them: the overlay was marked uncertain.
  const auto fresh_uncertain = [](const FrameMetrics& m) {
    return !m.repeated &&
           std::any_of(m.tools.begin(), m.tools.end(), [](const auto& t) { return t.uncertain; });
  };
  EXPECT_GE(count(r.frames, 1.35, 1.9, fresh_uncertain), 3U);

  // Every fault recovered within a second.
  ASSERT_EQ(f.faults.size(), 7U);
  for (const FaultRecovery& rec : f.faults) {
    ASSERT_TRUE(rec.recovery_s.has_value()) << rec.event.kind;
    EXPECT_LE(*rec.recovery_s, 1.0) << rec.event.kind;
    std::printf("%s: recovered after %.3f s\n", rec.event.kind.c_str(), *rec.recovery_s);
  }
  ASSERT_TRUE(f.recovery_s_max.has_value());
  EXPECT_EQ(f.unrecovered, 0U);
  EXPECT_GT(f.repeated_frames, 17U);
}

TEST(FaultPipeline, TheRunMustOutlastTheScheduleAndADatasetCannotBeOccluded) {
  PipelineOptions o = exactRun(20.0);
  o.faults = stormSchedule();
  EXPECT_THROW(o.validate(), Error);  // 27 s + d/2 + 1.5 s
  o.duration_s = 29.25;
  EXPECT_NO_THROW(o.validate());
  o.dataset = "somewhere";
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace sarpd::sim

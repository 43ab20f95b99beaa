// Timing the recovery after each fault (fault_metrics.hpp) on hand-made frames.

#include <gtest/gtest.h>

#include <sarpd/sim/fault_metrics.hpp>

namespace sarpd::sim {
namespace {

FrameMetrics frame(double t_s, double iou,
                   tracking::TrackStatus status = tracking::TrackStatus::kTracking) {
  FrameMetrics fm;
  fm.t = teleop::secondsToNs(t_s);
  fm.tools.resize(2);
  for (ToolFrameMetrics& tool : fm.tools) {
    tool.prediction_iou = iou;
    tool.tracking_status = status;
  }
  return fm;
}

TEST(FaultRecovery, TheFirstGoodFreshTrackedDisplayAfterTheFaultSettles) {
  const std::vector<FaultEvent> events = {{"outage to console", 1.0, 2.0, 2.5}};
  std::vector<FrameMetrics> frames = {frame(2.4, 0.95),  // before it settles: not counted
                                      frame(2.6, 0.5),   // IoU low
                                      frame(2.7, 0.95, tracking::TrackStatus::kLost),
                                      frame(2.8, 0.95), frame(2.9, 0.95)};
  frames[3].stale = true;  // the HUD still said stale
  const std::vector<FaultRecovery> r = timeRecoveries(events, frames);
  ASSERT_EQ(r.size(), 1U);
  ASSERT_TRUE(r[0].recovery_s);
  EXPECT_NEAR(*r[0].recovery_s, 0.4, 1e-9);
}

TEST(FaultRecovery, ARepeatedFrameOrOneToolBelowTheThresholdIsNotRecovered) {
  const std::vector<FaultEvent> events = {{"black frames", 1.0, 1.5, 2.0}};
  std::vector<FrameMetrics> frames = {frame(2.0, 0.9), frame(2.1, 0.9)};
  frames[0].repeated = true;
  frames[1].tools[1].prediction_iou = 0.79;
  EXPECT_FALSE(timeRecoveries(events, frames)[0].recovery_s.has_value());
  frames[1].tools[1].prediction_iou = 0.8;  // "back above 0.8": at the threshold counts
  EXPECT_NEAR(*timeRecoveries(events, frames)[0].recovery_s, 0.1, 1e-9);
  // Without tracking (no status) the IoU alone decides.
  frames[1].tools[0].tracking_status.reset();
  frames[1].tools[1].tracking_status.reset();
  EXPECT_TRUE(timeRecoveries(events, frames)[0].recovery_s.has_value());
}

TEST(FaultSummary, TheMaximumIsUnsetWhenAFaultNeverRecovered) {
  FaultSchedule s;
  s.name = "test";
  s.camera = {{{1.0, 1.5}, CameraFaultKind::kBlack}, {{3.0, 3.5}, CameraFaultKind::kFrozen}};
  std::vector<FrameMetrics> frames = {frame(1.9, 0.9), frame(2.2, 0.9), frame(4.0, 0.5)};
  frames[0].repeated = true;
  frames[0].stale = true;
  FaultSummary sum = summarizeFaults(s, 0.5, frames);
  EXPECT_EQ(sum.schedule, "test");
  ASSERT_EQ(sum.faults.size(), 2U);
  EXPECT_NEAR(*sum.faults[0].recovery_s, 0.2, 1e-9);
  EXPECT_FALSE(sum.faults[1].recovery_s);
  EXPECT_EQ(sum.unrecovered, 1U);
  EXPECT_FALSE(sum.recovery_s_max);
  EXPECT_EQ(sum.repeated_frames, 1U);
  EXPECT_EQ(sum.stale_frames, 1U);
  const nlohmann::json j = faultsJson(sum);
  EXPECT_TRUE(j["recovery_s_max"].is_null());
  EXPECT_TRUE(j["events"][1]["recovery_s"].is_null());
  EXPECT_EQ(j["events"][0]["kind"], "black frames");

  frames.push_back(frame(4.1, 0.9));
  sum = summarizeFaults(s, 0.5, frames);
  ASSERT_TRUE(sum.recovery_s_max);
  EXPECT_NEAR(*sum.faults[1].recovery_s, 0.1, 1e-9);
  EXPECT_NEAR(*sum.recovery_s_max, 0.2, 1e-9);
}

TEST(FaultSummary, JsonHasTheIssuesKeys) {
  FaultSummary sum;
  sum.schedule = "storm";
  sum.recovery_s_max = 0.5;
  sum.rejected.frames[static_cast<std::size_t>(FrameRejection::kBlack)] = 9;
  sum.rejected.master_commands = 30;
  sum.nan_in_commands = 0;
  sum.to_robot.outage_lost = 300;
  const nlohmann::json j = faultsJson(sum);
  EXPECT_DOUBLE_EQ(j["recovery_s_max"].get<double>(), 0.5);
  EXPECT_EQ(j["rejected_inputs"], 39);
  EXPECT_EQ(j["rejected"]["black"], 9);
  EXPECT_EQ(j["rejected"]["master commands"], 30);
  EXPECT_EQ(j["nan_in_commands"], 0);
  EXPECT_EQ(j["link"]["to_robot"]["outage_lost"], 300);
}

}  // namespace
}  // namespace sarpd::sim

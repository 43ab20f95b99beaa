#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/metrics.hpp>

namespace sarpd::sim {
namespace {

using nlohmann::json;

constexpr TimeNs kMs = 1'000'000;

TEST(Statistics, HandComputed) {
  // Sorted: 1 2 3 4 10. mean 20/5 = 4; median 3; p95: h = 0.95 * 4 = 3.8 -> 4 + 0.8 * 6 = 8.8.
  const auto s = computeStatistics({10.0, 2.0, 4.0, 1.0, 3.0});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->count, 5u);
  EXPECT_DOUBLE_EQ(s->mean, 4.0);
  EXPECT_DOUBLE_EQ(s->median, 3.0);
  EXPECT_NEAR(s->p95, 8.8, 1e-12);
  EXPECT_DOUBLE_EQ(s->min, 1.0);
  EXPECT_DOUBLE_EQ(s->max, 10.0);
}

TEST(Statistics, EvenCountMedianAndSingleSample) {
  // 1 2 3 4: median (2 + 3) / 2; p95: h = 2.85 -> 3 + 0.85 * 1.
  const auto s = computeStatistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s->median, 2.5);
  EXPECT_NEAR(s->p95, 3.85, 1e-12);
  const auto one = computeStatistics({7.0});
  EXPECT_DOUBLE_EQ(one->median, 7.0);
  EXPECT_DOUBLE_EQ(one->p95, 7.0);
  EXPECT_FALSE(computeStatistics({}).has_value());
  EXPECT_THROW((void)computeStatistics({1.0, std::nan("")}), Error);
}

FrameMetrics frame(int i, TimeNs t, double iou0, double iou1) {
  FrameMetrics f;
  f.frame = i;
  f.t = t;
  f.tools.resize(2);
  f.tools[0].prediction_iou = iou0;
  f.tools[1].prediction_iou = iou1;
  f.tools[0].prediction_tip_error = 0.001 * (i + 1);  // 1, 2, 3 ... mm
  f.tools[0].kinematics_only_tip_error = 0.010;
  f.display_fps = 30.0 + i;
  f.render_fps = 100.0 + i;
  f.render_time = 0.002 * (i + 1);
  return f;
}

TEST(MetricsAccumulator, PoolsToolsAndFiltersWarmup) {
  MetricsOptions options;
  options.warmup_s = 1.0;
  MetricsAccumulator acc(options);
  acc.add(frame(0, 500 * kMs, 0.0, 0.0));  // before warm-up ends (first = 500 ms): excluded
  acc.add(frame(1, 1500 * kMs, 0.8, 0.6));
  acc.add(frame(2, 2000 * kMs, 1.0, 0.4));
  acc.add(frame(3, 1200 * kMs, 0.9, 0.5));
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.frames, 4u);
  EXPECT_EQ(s.frames_summarised, 2u);  // 1500 and 2000 ms; 1200 ms < 500 + 1000 ms
  EXPECT_EQ(s.tools, 2u);
  // Pooled IoU over frames 1 and 2: 0.8 0.6 1.0 0.4 -> mean 0.7.
  ASSERT_TRUE(s.prediction_iou.all.has_value());
  EXPECT_DOUBLE_EQ(s.prediction_iou.all->mean, 0.7);
  EXPECT_EQ(s.prediction_iou.all->count, 4u);
  ASSERT_EQ(s.prediction_iou.per_tool.size(), 2u);
  EXPECT_DOUBLE_EQ(s.prediction_iou.per_tool[0]->mean, 0.9);
  EXPECT_DOUBLE_EQ(s.prediction_iou.per_tool[1]->mean, 0.5);
  EXPECT_FALSE(s.tracking_tip_error.all.has_value());
  EXPECT_FALSE(s.prediction_tip_error.per_tool[1].has_value());
  EXPECT_DOUBLE_EQ(s.display_fps.all->mean, 31.5);  // frames 1 and 2: 31, 32
  EXPECT_DOUBLE_EQ(s.render_fps.all->mean, 101.5);
}

TEST(MetricsAccumulator, NonFiniteSamplesAreCountedNotUsed) {
  MetricsAccumulator acc;
  FrameMetrics f = frame(0, 0, 0.5, 0.5);
  f.tools[1].prediction_iou = std::numeric_limits<double>::quiet_NaN();
  acc.add(f);
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.prediction_iou.non_finite, 1u);
  EXPECT_EQ(s.prediction_iou.all->count, 1u);
  EXPECT_FALSE(s.prediction_iou.per_tool[1].has_value());
  const std::string text = metricsJson(s, {}).dump();
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

// Status honesty: a tool labelled "tracking" whose tracked tip is more than 3 mm off is a wrong
// lock; the share is over the tool-frames labelled "tracking" only.
TEST(MetricsAccumulator, WrongLocksAreCountedAmongTheFramesLabelledTracking) {
  MetricsAccumulator acc;
  const auto add = [&](int i, tracking::TrackStatus status, double tip_error_m) {
    FrameMetrics f = frame(i, i * 33 * kMs, 0.5, 0.5);
    f.tools.resize(1);
    f.tools[0].tracking_status = status;
    f.tools[0].tracking_tip_error = tip_error_m;
    acc.add(f);
  };
  add(0, tracking::TrackStatus::kTracking, 0.5e-3);
  add(1, tracking::TrackStatus::kTracking, 3.5e-3);  // a wrong lock
  add(2, tracking::TrackStatus::kTracking, 2.9e-3);
  add(3, tracking::TrackStatus::kTracking, 1.0e-3);
  add(4, tracking::TrackStatus::kLost, 9.0e-3);  // honest: not labelled tracking
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.tracking_frames_scored, 4U);
  ASSERT_TRUE(s.wrong_lock_share.has_value());
  EXPECT_DOUBLE_EQ(*s.wrong_lock_share, 0.25);
  const nlohmann::json j = metricsJson(s, {});
  EXPECT_DOUBLE_EQ(j["tracking"]["wrong_lock_share"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["tracking"]["wrong_lock_tip_error_mm"].get<double>(), 3.0);
  EXPECT_TRUE(
      metricsJson(MetricsAccumulator().summary(), {})["tracking"]["wrong_lock_share"].is_null());
}

// "including_warmup" keeps the pooled means only, of a summary over every frame.
TEST(MetricsJson, IncludingWarmupHasTheMeansOfEveryFrame) {
  MetricsAccumulator warm({.warmup_s = 1.0});
  MetricsAccumulator every;
  for (int i = 0; i < 4; ++i) {
    warm.add(frame(i, i * 500 * kMs, 0.2 * i, 0.2 * i));
    every.add(frame(i, i * 500 * kMs, 0.2 * i, 0.2 * i));
  }
  const nlohmann::json j = includingWarmupJson(every.summary(), {});
  // IoU 0, 0.2, 0.4, 0.6 over every frame; 0.4, 0.6 from 1 s.
  EXPECT_NEAR(j["prediction"]["iou_mean"].get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(metricsJson(warm.summary(), {})["prediction"]["iou_mean"].get<double>(), 0.5, 1e-9);
  EXPECT_FALSE(j["prediction"].contains("iou_p95"));
  EXPECT_FALSE(j["prediction"].contains("per_tool"));
  EXPECT_TRUE(j["tracking"].contains("tracking_share"));
  EXPECT_TRUE(j["kinematics_only"].contains("tip_error_mm_mean"));
}

TEST(MetricsOptions, Validate) {
  MetricsOptions o;
  o.warmup_s = -1.0;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_THROW(MetricsAccumulator{o}, Error);
  try {
    o.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MetricsOptions.warmup_s"), std::string::npos);
  }
}

RunInfo run() {
  RunInfo r;
  r.scenario = "peg-transfer";
  r.seed = 42;
  r.delay_s = 1.0;
  r.tracking_enabled = false;
  r.tool_names = {"PSM1", "PSM2"};
  return r;
}

MetricsSummary sampleSummary() {
  MetricsAccumulator acc;
  for (int i = 0; i < 5; ++i)
    acc.add(frame(i, i * 40 * kMs, 0.9, 0.7));
  return acc.summary();
}

// Tool 1 hidden in frames 3-6 (100 ms apart): "lost" from frame 4, "tracking" again from frame 9;
// a second occlusion from frame 11 lasts to the end and is never lost. Tool 0 is never hidden.
TEST(MetricsAccumulator, OcclusionsLostAndReacquired) {
  MetricsAccumulator acc;
  for (int i = 0; i < 14; ++i) {
    FrameMetrics f;
    f.t = i * 100 * kMs;
    f.frame = i;
    f.tools.resize(2);
    f.tools[0].occluded = false;
    f.tools[0].tracking_status = tracking::TrackStatus::kTracking;
    const bool hidden = (i >= 3 && i <= 6) || i >= 11;
    f.tools[1].occluded = hidden;
    f.tools[1].tracking_status = (i >= 4 && i <= 8)
                                     ? tracking::TrackStatus::kLost
                                     : (i == 3 || i >= 9 ? tracking::TrackStatus::kTracking
                                                         : tracking::TrackStatus::kInitialising);
    acc.add(f);
  }
  const MetricsSummary s = acc.summary();
  ASSERT_EQ(s.occlusions.size(), 2U);
  EXPECT_EQ(s.occlusions[0].tool, 1U);
  EXPECT_EQ(s.occlusions[0].start, 300 * kMs);
  ASSERT_TRUE(s.occlusions[0].end.has_value());
  EXPECT_EQ(*s.occlusions[0].end, 700 * kMs);
  EXPECT_NEAR(*s.occlusions[0].lost_after_s, 0.1, 1e-9);
  EXPECT_NEAR(*s.occlusions[0].reacquired_after_s, 0.2, 1e-9);
  EXPECT_EQ(s.occlusions[1].start, 1100 * kMs);
  EXPECT_FALSE(s.occlusions[1].end.has_value());
  EXPECT_FALSE(s.occlusions[1].lost_after_s.has_value());
  EXPECT_FALSE(s.occlusions[1].reacquired_after_s.has_value());
  const json j = metricsJson(s, run());
  ASSERT_EQ(j["tracking"]["occlusions"].size(), 2U);
  EXPECT_EQ(j["tracking"]["occlusions"][0]["tool"], "PSM2");
  EXPECT_DOUBLE_EQ(j["tracking"]["occlusions"][0]["start_s"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["tracking"]["occlusions"][0]["duration_s"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["tracking"]["occlusions"][0]["reacquired_after_s"].get<double>(), 0.2);
  EXPECT_TRUE(j["tracking"]["occlusions"][1]["reacquired_after_s"].is_null());
}

// Issue 31: the visible-part IoU and the on-top IoU over the covered tool-frames only, the
// judged share against the true one, the misses and the false alarms.
TEST(MetricsAccumulator, TissueFiguresOverTheCoveredFrames) {
  MetricsAccumulator acc;
  // Tool 0: covered (true 0.5) in frames 0-3, judged 0.45, visible IoU 0.9, on top 0.6; then
  // uncovered (true 0) in frames 4-7, judged 0 except frame 7 (0.2: a false alarm).
  // Tool 1: covered (true 0.4) in frames 0-1 and missed (judged 0.02).
  for (int i = 0; i < 8; ++i) {
    FrameMetrics f;
    f.t = i * 100 * kMs;
    f.frame = i;
    f.tools.resize(2);
    ToolFrameMetrics& t0 = f.tools[0];
    t0.prediction_iou = i < 4 ? 0.6 : 0.8;
    t0.tissue_cover_true = i < 4 ? 0.5 : 0.0;
    t0.tissue_cover_judged = i < 4 ? 0.45 : (i == 7 ? 0.2 : 0.0);
    t0.visible_iou = i < 4 ? 0.9 : 0.8;
    ToolFrameMetrics& t1 = f.tools[1];
    t1.prediction_iou = 0.7;
    if (i < 2) {
      t1.tissue_cover_true = 0.4;
      t1.tissue_cover_judged = 0.02;
      t1.visible_iou = 0.5;
    }
    acc.add(f);
  }
  const MetricsSummary s = acc.summary();
  EXPECT_EQ(s.covered_tool_frames, 6U);
  ASSERT_TRUE(s.visible_iou_covered.all);
  EXPECT_EQ(s.visible_iou_covered.all->count, 6U);
  EXPECT_NEAR(s.visible_iou_covered.all->mean, (4 * 0.9 + 2 * 0.5) / 6.0, 1e-12);
  ASSERT_TRUE(s.on_top_iou_covered.all);
  EXPECT_NEAR(s.on_top_iou_covered.all->mean, (4 * 0.6 + 2 * 0.7) / 6.0, 1e-12);
  ASSERT_TRUE(s.tissue_cover_error.all);
  EXPECT_EQ(s.tissue_cover_error.all->count, 10U);
  EXPECT_NEAR(s.tissue_cover_error.all->mean, (4 * 0.05 + 0.2 + 2 * 0.38) / 10.0, 1e-12);
  ASSERT_TRUE(s.tissue_missed_share);
  EXPECT_NEAR(*s.tissue_missed_share, 2.0 / 6.0, 1e-12);
  ASSERT_TRUE(s.tissue_false_share);
  EXPECT_NEAR(*s.tissue_false_share, 1.0 / 4.0, 1e-12);

  const json j = metricsJson(s, run());
  EXPECT_NEAR(j["prediction"]["visible_iou_mean"].get<double>(), (4 * 0.9 + 2 * 0.5) / 6.0, 1e-6);
  EXPECT_NEAR(j["prediction"]["on_top_iou_mean"].get<double>(), (4 * 0.6 + 2 * 0.7) / 6.0, 1e-6);
  EXPECT_EQ(j["occlusion"]["covered_tool_frames"], 6);
  EXPECT_DOUBLE_EQ(j["occlusion"]["covered_share"].get<double>(), kCoveredShare);
  EXPECT_NEAR(j["occlusion"]["per_tool"]["PSM2"]["judged_share_mean"].get<double>(), 0.02, 1e-6);
  EXPECT_NEAR(j["occlusion"]["false_share"].get<double>(), 0.25, 1e-6);
}

TEST(MetricsJson, TissueFiguresAreNullWithoutTissue) {
  const json j = metricsJson(sampleSummary(), run());
  EXPECT_TRUE(j["prediction"]["visible_iou_mean"].is_null());
  EXPECT_TRUE(j["occlusion"]["true_share_mean"].is_null());
  EXPECT_TRUE(j["occlusion"]["missed_share"].is_null());
  EXPECT_EQ(j["occlusion"]["covered_tool_frames"], 0);
  EXPECT_TRUE(j["occlusion"]["depth_status"].empty());
  RunInfo with_depth = run();
  with_depth.tissue_depth_displays = {{"measured", 40}, {"no valid depth", 2}};
  const json d = metricsJson(sampleSummary(), with_depth);
  EXPECT_EQ(d["occlusion"]["depth_status"]["no valid depth"], 2);
  EXPECT_EQ(d["occlusion"]["depth_status"]["measured"], 40);
}

TEST(MetricsJson, StableKeysUnitsAndNulls) {
  const json j = metricsJson(sampleSummary(), run());
  for (const char* key :
       {"/prediction/iou_mean", "/prediction/tip_error_mm_mean", "/tracking/tip_error_mm_mean",
        "/kinematics_only/tip_error_mm_mean", "/render/fps_mean", "/frames", "/delay_s",
        "/scenario", "/seed", "/prediction/iou_median", "/prediction/iou_p95",
        "/prediction/iou_max", "/prediction/per_tool/PSM1/iou_mean",
        "/prediction/per_tool/PSM2/iou_mean"})
    EXPECT_TRUE(j.contains(json::json_pointer(key))) << key;
  EXPECT_EQ(j["scenario"], "peg-transfer");
  EXPECT_EQ(j["seed"], 42u);
  EXPECT_EQ(j["frames"], 5u);
  EXPECT_DOUBLE_EQ(j["delay_s"].get<double>(), 1.0);
  // Pooled IoU: five 0.9 and five 0.7 -> 0.8. Tip error: 1..5 mm -> 3 mm (m converted to mm).
  EXPECT_NEAR(j["prediction"]["iou_mean"].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(j["prediction"]["tip_error_mm_mean"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["prediction"]["tip_error_mm_max"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(j["kinematics_only"]["tip_error_mm_mean"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["render"]["fps_mean"].get<double>(), 32.0, 1e-9);
  // Never measured: null, with a zero count.
  EXPECT_TRUE(j["tracking"]["tip_error_mm_mean"].is_null());
  EXPECT_TRUE(j["tracking"]["tip_error_mm_p95"].is_null());
  EXPECT_EQ(j["tracking"]["tip_error_mm_count"], 0u);
  EXPECT_TRUE(j["prediction"]["per_tool"]["PSM2"]["tip_error_mm_mean"].is_null());
  // The wall-clock measurements are in timing.json only: render.fps is the display rate.
  for (const char* key :
       {"/render/latency_ms_mean", "/render/passthrough_fps_mean", "/render/ms_mean", "/wall_s"})
    EXPECT_FALSE(j.contains(json::json_pointer(key))) << key;
}

TEST(TimingJson, WallClockMeasurementsInTheirUnits) {
  const TimingInfo timing{.mode = "lockstep", .wall_s = 4.0, .simulated_s = 2.0};
  const json j = timingJson(sampleSummary(), run(), timing);
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_EQ(j["frames"], 5u);
  EXPECT_DOUBLE_EQ(j["wall_s"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["realtime_factor"].get<double>(), 0.5);
  // Renderer throughput 100..104 fps -> 102; render time 2..10 ms -> 6 ms (s converted to ms).
  EXPECT_NEAR(j["render"]["fps_mean"].get<double>(), 102.0, 1e-9);
  EXPECT_NEAR(j["render"]["ms_mean"].get<double>(), 6.0, 1e-9);
  EXPECT_TRUE(j["render"]["latency_ms_mean"].is_null());
  EXPECT_EQ(j["render"]["latency_ms_count"], 0u);
  EXPECT_TRUE(
      timingJson(sampleSummary(), run(), {.mode = "lockstep", .wall_s = 0.0})["realtime_factor"]
          .is_null());
}

TEST(MetricsJson, ByteIdenticalForIdenticalInputInAnyOrder) {
  MetricsAccumulator forward, backward;
  for (int i = 0; i < 50; ++i)
    forward.add(frame(i, i * 33 * kMs, 0.1 * (i % 7), 0.3));
  for (int i = 49; i >= 0; --i)
    backward.add(frame(i, i * 33 * kMs, 0.1 * (i % 7), 0.3));
  const std::string a = metricsJson(forward.summary(), run()).dump(2);
  const std::string b = metricsJson(forward.summary(), run()).dump(2);
  const std::string c = metricsJson(backward.summary(), run()).dump(2);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

TEST(MetricsJson, EmptyRunIsAllNull) {
  const json j = metricsJson(MetricsAccumulator{}.summary(), run());
  EXPECT_EQ(j["frames"], 0u);
  EXPECT_TRUE(j["prediction"]["iou_mean"].is_null());
  EXPECT_TRUE(j["render"]["fps_mean"].is_null());
}

TEST(MetricsJson, DuplicateToolNamesThrow) {
  RunInfo r = run();
  r.tool_names = {"PSM1", "PSM1"};
  EXPECT_THROW((void)metricsJson(sampleSummary(), r), Error);
}

}  // namespace
}  // namespace sarpd::sim

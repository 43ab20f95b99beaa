// The region-based search of tool_acquisition.hpp on the tracker tests' synthetic frames
// (tracking_test_scene.hpp): the tool drawn through the true hand-eye, the search started from a
// calibration 15 mm / 8 degrees off.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>

#include "tracking_test_scene.hpp"
#include "tracking_test_util.hpp"

namespace sarpd::tracking {
namespace {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;
using test::Scene;
using test::testRig;
using test::trueHandEye;

/// A calibration translation_m / rotation_rad off the truth in random directions (in the base
/// frame, as a hand-eye error is).
Pose offCalibration(std::mt19937& rng, double translation_m, double rotation_rad) {
  Vec6 x;
  x << test::randomUnit(rng) * translation_m, test::randomUnit(rng) * rotation_rad;
  return trueHandEye() * geometry::se3Exp(x);
}

/// Mean distance (full-size pixels) of the tool's keypoints at frame k between two hand-eyes.
double keypointDistancePx(const Scene& scene, const Pose& A, const Pose& B, int k) {
  const camera::CameraModel cam = testRig().left;
  const kinematics::PsmFk fk = scene.fk(k);
  double sum = 0.0;
  int n = 0;
  for (const kinematics::ToolKeypoint& key : scene.tool().keypoints) {
    const Vec3 p = fk.link(key.link) * key.p_link;
    const auto a = camera::project(cam, A * p);
    const auto b = camera::project(cam, B * p);
    if (!a || !b) continue;
    sum += (*a - *b).norm();
    ++n;
  }
  return n > 0 ? sum / n : 1e9;
}

/// The log-odds of the scene's left image of frame k at the search's scoring size.
cv::Mat sceneLogOdds(const Scene& scene, const camera::CameraModel& scoring, int k) {
  const cv::Mat image = scene.image(testRig().left, trueHandEye(), scene.fk(k), k);
  cv::Mat small;
  cv::resize(image, small, cv::Size(scoring.width, scoring.height), 0.0, 0.0, cv::INTER_AREA);
  return instrumentLogOdds(small);
}

TEST(InstrumentLogOdds, TheColourClasses) {
  // BGR: the simulator's shaft, its metal wrist, its board, tissue, a ring, a warm grey, black.
  const std::vector<cv::Vec3b> colours{{31, 31, 31}, {91, 88, 84},    {121, 133, 137}, {41, 44, 75},
                                       {31, 75, 22}, {100, 104, 108}, {0, 0, 0}};
  cv::Mat image(1, static_cast<int>(colours.size()), CV_8UC3);
  for (std::size_t i = 0; i < colours.size(); ++i)
    image.at<cv::Vec3b>(0, static_cast<int>(i)) = colours[i];
  const cv::Mat l = instrumentLogOdds(image);
  ASSERT_EQ(l.type(), CV_32FC1);
  ASSERT_EQ(l.size(), image.size());
  const float instrument = std::log(0.85F / 0.15F);
  const float background = std::log(0.1F / 0.9F);
  const std::vector<float> expected{instrument, instrument, background, background,
                                    background, 0.0F,       0.0F};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(l.at<float>(0, static_cast<int>(i)), expected[i], 1e-5) << "colour " << i;
}

TEST(InstrumentLogOdds, Checks) {
  EXPECT_THROW((void)instrumentLogOdds(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))), Error);
  EXPECT_THROW((void)instrumentLogOdds(cv::Mat()), Error);
  ToolColourOptions o;
  o.ambiguous_warmth = 0.0;  // below max_warmth
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("ambiguous_warmth"), std::string::npos);
  o = {};
  o.instrument_probability = 1.0;
  EXPECT_THROW(o.validate(), Error);
}

TEST(ToolAcquirer, TheSilhouetteCoversTheRasterAndTheShaftBeyondIt) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  EXPECT_EQ(cam.width, 360);
  EXPECT_EQ(cam.height, 288);
  const ToolRasterizer raster(scene.tool().parts);
  for (int k = 0; k < 120; k += 15) {
    const kinematics::PsmFk fk = scene.fk(k);
    const cv::Mat sil = acquirer.silhouette(cam, trueHandEye(), fk);
    const ToolRaster r = raster.draw(cam, trueHandEye(), fk, 0);
    cv::Mat drawn(sil.size(), CV_8UC1, cv::Scalar(0));
    drawn(r.roi).setTo(255, r.part > 0);
    const int both = cv::countNonZero(sil & drawn);
    const int raster_px = cv::countNonZero(drawn);
    const int sil_px = cv::countNonZero(sil);
    ASSERT_GT(raster_px, 100);
    // Every pixel of the raster is in the silhouette, up to the rounding of its outline.
    EXPECT_GT(static_cast<double>(both) / raster_px, 0.95) << "frame " << k;
    // The shaft runs from the wrist past the lens (the base is behind the camera): the raster
    // leaves out its rings that reach behind the near plane, the silhouette draws it to there.
    EXPECT_GE(sil_px, raster_px) << "frame " << k;
  }
}

TEST(ToolAcquirer, FindsTheToolFrom15mmAnd8Degrees) {
  std::mt19937 rng(11);
  const ToolAcquisitionOptions options;
  const HandEyeTrackerOptions tracker;  // its acceptance of a search's result
  double worst = 0.0;
  double before_sum = 0.0;
  double after_sum = 0.0;
  const int trials = 6;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose calib = offCalibration(rng, 0.015, 8.0 * M_PI / 180.0);
    const Scene scene(calib);
    const ToolAcquirer acquirer(scene.tool().parts, options);
    const camera::CameraModel cam = scoringCamera(testRig().left, options);
    const int k = 20 * trial;
    const cv::Mat log_odds = sceneLogOdds(scene, cam, k);
    const kinematics::PsmFk fk = scene.fk(k);
    const auto t0 = std::chrono::steady_clock::now();
    const ToolAcquisitionResult a = acquirer.acquire(cam, log_odds, calib, fk);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SilhouetteScore truth = acquirer.score(cam, log_odds, trueHandEye(), fk);
    const double before = keypointDistancePx(scene, calib, trueHandEye(), k);
    const double after = keypointDistancePx(scene, a.T_cam_base, trueHandEye(), k);
    std::printf(
        "trial %d: keypoints %.0f px off -> %.1f px; score %.3f (truth %.3f, "
        "calibration %.3f), %d hypotheses in %.3f s\n",
        trial, before, after, a.best.normalised, truth.normalised, a.prior.normalised, a.hypotheses,
        seconds);
    EXPECT_EQ(a.hypotheses, options.samples + 1 + options.iterations * options.population);
    // The search scores nearly what the truth does (it maximises the score, less a small
    // prior; at the scoring width of 360 px a silhouette a pixel off loses more of its score
    // than at 180, where this bound was 0.9), and well enough for the tracker to take it.
    EXPECT_GT(a.best.score, 0.8 * truth.score) << "trial " << trial;
    EXPECT_GE(a.best.normalised, tracker.acquisition.min_score) << "trial " << trial;
    EXPECT_GE(a.best.silhouette_px, tracker.acquisition.min_pixels) << "trial " << trial;
    worst = std::max(worst, after);
    before_sum += before;
    after_sum += after;
  }
  // The keypoints' windows are 8 to 160 px: the search brings the tool well within them.
  EXPECT_LT(worst, 40.0);
  EXPECT_LT(after_sum, 0.15 * before_sum);
}

TEST(ToolAcquirer, TheScoreIsTheSumOfTheLogOddsUnderTheSilhouette) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  std::mt19937 rng(2);
  for (int trial = 0; trial < 12; ++trial) {
    const int k = 10 * trial;
    // Hypotheses up to 20 mm / 10 degrees off: some of them partly out of view.
    const Pose T = offCalibration(rng, 0.02 * (trial % 4) / 3.0, 0.175 * (trial % 3) / 2.0);
    const cv::Mat log_odds = sceneLogOdds(scene, cam, k);
    const SilhouetteScore s = acquirer.score(cam, log_odds, T, scene.fk(k));
    const cv::Mat inside = acquirer.silhouette(cam, T, scene.fk(k));
    cv::Mat masked = cv::Mat::zeros(log_odds.size(), CV_32FC1);
    log_odds.copyTo(masked, inside);
    EXPECT_EQ(s.silhouette_px, cv::countNonZero(inside)) << "trial " << trial;
    EXPECT_NEAR(s.score, cv::sum(masked)[0], 1e-3 * (1.0 + std::abs(s.score))) << "trial " << trial;
  }
}

/// Intersection over union of two masks.
double iou(const cv::Mat& a, const cv::Mat& b) {
  const int both = cv::countNonZero(a & b);
  const int either = cv::countNonZero(a | b);
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// A tool entering the view: a sliver of it at the border (as the simulator's seed 1 starts,
// docs/tracking.md), beside grey distractors that look like an instrument (the simulator's
// pegs). Uniform hypotheses seldom put a silhouette on the sliver; anchored ones do.
TEST(ToolAcquirer, FindsASliverAtTheBorderWithAnchoredHypotheses) {
  const Scene scene;
  const ToolAcquisitionOptions anchored;
  ToolAcquisitionOptions uniform = anchored;
  uniform.anchored_share = 0.0;
  const ToolAcquirer with_anchors(scene.tool().parts, anchored);
  const ToolAcquirer without(scene.tool().parts, uniform);
  const HandEyeTrackerOptions tracker;  // its acceptance of a search's result
  const camera::CameraModel full = testRig().left;
  const camera::CameraModel cam = scoringCamera(full, anchored);
  const int k = 0;
  const kinematics::PsmFk fk = scene.fk(k);
  // The truth: the tests' hand-eye moved sideways in the camera frame, away from the image's
  // centre, until 120-400 px of the tool are in view at the scoring size.
  Pose truth = trueHandEye();
  cv::Mat truth_mask = with_anchors.silhouette(cam, truth, fk);
  const cv::Moments m = cv::moments(truth_mask, true);
  ASSERT_GT(m.m00, 0.0);
  const double side = m.m10 / m.m00 > 0.5 * cam.width ? 1.0 : -1.0;
  for (int step = 0; step < 400 && cv::countNonZero(truth_mask) > 400; ++step) {
    Pose shift = Pose::Identity();
    shift.translation() = Vec3(side * 0.0005, 0.0, 0.0);
    truth = shift * truth;
    truth_mask = with_anchors.silhouette(cam, truth, fk);
  }
  const int sliver_px = cv::countNonZero(truth_mask);
  ASSERT_GE(sliver_px, 120);
  ASSERT_LE(sliver_px, 400);
  cv::Mat image = scene.image(full, truth, fk, k);
  for (int i = 0; i < 5; ++i) {
    const cv::Point centre(120 + 120 * i, 150 + 60 * (i % 3));
    cv::circle(image, centre, 14, cv::Scalar(112, 110, 108), cv::FILLED);
  }
  cv::Mat small;
  cv::resize(image, small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
  const cv::Mat log_odds = instrumentLogOdds(small);
  std::mt19937 rng(5);
  const int trials = 6;
  int found_with = 0;
  int found_without = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Vec6 x;
    x << test::randomUnit(rng) * 0.015, test::randomUnit(rng) * (8.0 * M_PI / 180.0);
    const Pose calib = truth * geometry::se3Exp(x);
    const auto found = [&](const ToolAcquirer& acquirer) {
      const ToolAcquisitionResult a = acquirer.acquire(cam, log_odds, calib, fk);
      const double overlap = iou(acquirer.silhouette(cam, a.T_cam_base, fk), truth_mask);
      const bool taken = a.best.normalised >= tracker.acquisition.min_score &&
                         a.best.silhouette_px >= tracker.acquisition.min_pixels;
      std::printf("trial %d, %s: %d px in view (truth %d), score %.2f, IoU with the truth %.2f\n",
                  trial, &acquirer == &with_anchors ? "anchored" : "uniform ", a.best.silhouette_px,
                  sliver_px, a.best.normalised, overlap);
      return taken && overlap >= 0.5;
    };
    found_with += found(with_anchors) ? 1 : 0;
    found_without += found(without) ? 1 : 0;
  }
  EXPECT_GE(found_with, 4);
  EXPECT_GE(found_with, found_without + 2);
}

TEST(ToolAcquirer, FindsNothingWhereNoToolIs) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  // Tissue-red noise, and a black frame (no colour: ambiguous, so no evidence either way).
  cv::Mat tissue(cam.height, cam.width, CV_8UC3);
  cv::randu(tissue, cv::Scalar(40, 40, 120), cv::Scalar(90, 90, 220));
  const cv::Mat black(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  const HandEyeTrackerOptions tracker;
  for (const cv::Mat& image : {tissue, black}) {
    const ToolAcquisitionResult a =
        acquirer.acquire(cam, instrumentLogOdds(image), test::calibratedHandEye(), scene.fk(0));
    EXPECT_LT(a.best.normalised, tracker.acquisition.min_score);
    EXPECT_LE(a.best.score, 0.0);
  }
}

TEST(ToolAcquirer, DeterministicAndChecked) {
  const Scene scene;
  ToolAcquisitionOptions options;
  options.samples = 100;
  options.iterations = 2;
  const ToolAcquirer acquirer(scene.tool().parts, options);
  const camera::CameraModel cam = scoringCamera(testRig().left, options);
  const cv::Mat log_odds = sceneLogOdds(scene, cam, 0);
  const ToolAcquisitionResult a =
      acquirer.acquire(cam, log_odds, test::calibratedHandEye(), scene.fk(0));
  const ToolAcquisitionResult b =
      acquirer.acquire(cam, log_odds, test::calibratedHandEye(), scene.fk(0));
  EXPECT_EQ(a.T_cam_base.matrix(), b.T_cam_base.matrix());
  EXPECT_EQ(a.best.score, b.best.score);
  // A log-odds image of another size or type.
  EXPECT_THROW((void)acquirer.acquire(cam, cv::Mat(10, 10, CV_32FC1, cv::Scalar(0)),
                                      test::calibratedHandEye(), scene.fk(0)),
               Error);
  EXPECT_THROW((void)acquirer.score(cam, cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(0)),
                                    test::calibratedHandEye(), scene.fk(0)),
               Error);
  // Options name their field.
  ToolAcquisitionOptions bad;
  bad.elites = bad.population + 1;
  EXPECT_NE(testing::errorOf([&] { bad.validate(); }).find("elites"), std::string::npos);
  bad = {};
  bad.anchored_share = 1.5;
  EXPECT_NE(testing::errorOf([&] { bad.validate(); }).find("anchored_share"), std::string::npos);
  bad = {};
  bad.max_rotation_rad = 2.0;
  EXPECT_THROW(ToolAcquirer(scene.tool().parts, bad), Error);
  EXPECT_THROW(ToolAcquirer({}, options), Error);
}

}  // namespace
}  // namespace sarpd::tracking

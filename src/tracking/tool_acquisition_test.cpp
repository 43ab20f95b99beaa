// The region-based search of tool_acquisition.hpp on the tracker tests' synthetic frames
// (tracking_test_scene.hpp): the tool drawn through the true hand-eye, the search started from a
// calibration 15 mm / 8 degrees off.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>

#include "acquisition_choice.hpp"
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

/// The scene's left image of frame k through `T_true` at the search's scoring size, its BGR
/// channels scaled by `light` (a light of another colour, with no white balance), or grey.
cv::Mat sceneImage(const Scene& scene, const camera::CameraModel& scoring, int k,
                   const cv::Scalar& light = {1.0, 1.0, 1.0}, bool grey = false) {
  cv::Mat image = scene.image(testRig().left, trueHandEye(), scene.fk(k), k);
  cv::multiply(image, light, image);
  if (grey) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  cv::Mat small;
  cv::resize(image, small, cv::Size(scoring.width, scoring.height), 0.0, 0.0, cv::INTER_AREA);
  return small;
}

cv::Mat sceneBins(const Scene& scene, const camera::CameraModel& scoring, int k) {
  return colourBins(sceneImage(scene, scoring, k));
}

TEST(ColourBins, QuantisesEachChannelOrTheGreyLevel) {
  const ColourBinOptions o;  // 8 levels per channel, 32 grey levels
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 0};
  bgr.at<cv::Vec3b>(0, 1) = {255, 255, 255};
  bgr.at<cv::Vec3b>(0, 2) = {31, 32, 200};  // levels 0, 1, 6
  const cv::Mat b = colourBins(bgr, o);
  ASSERT_EQ(b.type(), CV_16UC1);
  ASSERT_EQ(b.size(), bgr.size());
  EXPECT_EQ(b.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(b.at<std::uint16_t>(0, 1), 511);
  EXPECT_EQ(b.at<std::uint16_t>(0, 2), (0 * 8 + 1) * 8 + 6);
  EXPECT_EQ(colourBinCount(3, o), 512);
  const cv::Mat grey = (cv::Mat_<std::uint8_t>(1, 3) << 0, 7, 8);
  const cv::Mat g = colourBins(grey, o);
  EXPECT_EQ(g.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(g.at<std::uint16_t>(0, 1), 0);
  EXPECT_EQ(g.at<std::uint16_t>(0, 2), 1);
  EXPECT_EQ(colourBinCount(1, o), 32);
}

TEST(ColourBins, Checks) {
  EXPECT_THROW((void)colourBins(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0))), Error);
  EXPECT_THROW((void)colourBins(cv::Mat()), Error);
  ColourBinOptions o;
  o.levels = 1;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("levels"), std::string::npos);
  o = {};
  o.grey_levels = 300;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("grey_levels"), std::string::npos);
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

/// Searches from calibrations 15 mm / 8 degrees off in six frames of the scene, drawn under
/// `light` (or grey), and checks that the search brings the tool within the keypoints' windows.
void expectFoundFrom15mmAnd8Degrees(const cv::Scalar& light, bool grey) {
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
    const cv::Mat bins = colourBins(sceneImage(scene, cam, k, light, grey));
    const kinematics::PsmFk fk = scene.fk(k);
    const auto t0 = std::chrono::steady_clock::now();
    const ToolAcquisitionResult a = acquirer.acquire(cam, bins, calib, fk);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SilhouetteScore truth = acquirer.score(cam, bins, trueHandEye(), fk);
    const double before = keypointDistancePx(scene, calib, trueHandEye(), k);
    const double after = keypointDistancePx(scene, a.T_cam_base, trueHandEye(), k);
    std::printf(
        "trial %d: keypoints %.0f px off -> %.1f px; score %.0f, normalised %.3f (truth %.0f, "
        "%.3f; calibration %.3f), %d hypotheses in %.3f s\n",
        trial, before, after, a.best.score, a.best.normalised, truth.score, truth.normalised,
        a.prior.normalised, a.hypotheses, seconds);
    // The search's (the first hypotheses, then each of its two chains' iterations), then per
    // chain the prior and its elites again against their bands, then its refinement's.
    EXPECT_EQ(a.hypotheses,
              options.samples + 1 + 2 * options.iterations * options.population +
                  2 * (1 + options.elites + options.refine_iterations * options.population));
    // The search scores near what the truth does (the region score falls off steeply within a
    // few pixels, so the cross-entropy iterations end 0.75-0.97 of the way; the keypoints
    // finish from there), and well enough for the tracker to take it.
    // One candidate per chain's refinement; the result is the better one.
    ASSERT_EQ(a.candidates.size(), 2U);
    const ToolAcquisitionCandidate& better =
        a.candidates[0].objective >= a.candidates[1].objective ? a.candidates[0] : a.candidates[1];
    EXPECT_EQ(a.T_cam_base.matrix(), better.T_cam_base.matrix());
    EXPECT_EQ(a.best.score, better.score.score);
    EXPECT_GT(a.best.score, 0.7 * truth.score) << "trial " << trial;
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

TEST(ToolAcquirer, FindsTheToolFrom15mmAnd8Degrees) {
  expectFoundFrom15mmAnd8Degrees({1.0, 1.0, 1.0}, false);
}

// No colour is taken to be an instrument's: a warm light on a camera that is not white-balanced
// (a grey tool then looks as warm as the scene), or a grey camera, changes nothing.
TEST(ToolAcquirer, FindsTheToolUnderAWarmLightAndInGrey) {
  expectFoundFrom15mmAnd8Degrees({0.45, 0.93, 1.41}, false);  // BGR: about 3400 K
  expectFoundFrom15mmAnd8Degrees({1.0, 1.0, 1.0}, true);
}

TEST(ToolAcquirer, TheScoreIsTheInformationTheSilhouetteGainsOverItsBand) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  const int r = acquirer.options().band_px;
  std::mt19937 rng(2);
  int ignored_in_all = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int k = 10 * trial;
    // Hypotheses up to 20 mm / 10 degrees off: some of them partly out of view.
    const Pose T = offCalibration(rng, 0.02 * (trial % 4) / 3.0, 0.175 * (trial % 3) / 2.0);
    cv::Mat bins = sceneBins(scene, cam, k);
    const cv::Mat inside = acquirer.silhouette(cam, T, scene.fk(k));
    // Tracked tools, say: a strip at the border, and the left third of the silhouette's bounds.
    bins(cv::Rect(0, 0, 60, cam.height)).setTo(kIgnoredBin);
    const cv::Rect bounds = cv::boundingRect(inside);
    bins(cv::Rect(bounds.x, bounds.y, bounds.width / 3, bounds.height)).setTo(kIgnoredBin);
    const SilhouetteScore s = acquirer.score(cam, bins, T, scene.fk(k));
    // The mutual information of the labelling (silhouette or band) and the colour bin, from
    // the joint distribution, times the pixels, less (K - 1) / 2.
    cv::Mat near;
    cv::dilate(inside, near, cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
    std::vector<std::array<double, 2>> joint(512, {0.0, 0.0});
    double n = 0.0;
    int ignored = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const std::uint16_t b = bins.at<std::uint16_t>(y, x);
        if (b == kIgnoredBin && inside.at<std::uint8_t>(y, x) != 0) ++ignored;
        if (near.at<std::uint8_t>(y, x) == 0 || b == kIgnoredBin) continue;
        joint[b][inside.at<std::uint8_t>(y, x) != 0 ? 0 : 1] += 1.0;
        n += 1.0;
      }
    std::array<double, 2> label{0.0, 0.0};
    int occupied = 0;
    for (const auto& j : joint) {
      label[0] += j[0];
      label[1] += j[1];
      occupied += j[0] + j[1] > 0.0 ? 1 : 0;
    }
    double mi = 0.0;
    for (const auto& j : joint)
      for (int l = 0; l < 2; ++l)
        if (j[l] > 0.0) mi += j[l] / n * std::log(j[l] * n / (label[l] * (j[0] + j[1])));
    EXPECT_EQ(s.silhouette_px, static_cast<int>(label[0])) << "trial " << trial;
    EXPECT_EQ(s.ignored_px, ignored) << "trial " << trial;
    ignored_in_all += ignored;
    const double expected = n * mi - 0.5 * (occupied - 1);
    EXPECT_NEAR(s.score, expected, 1e-6 * (1.0 + std::abs(expected))) << "trial " << trial;
    const double entropy =
        -n * (label[0] / n * std::log(label[0] / n) + label[1] / n * std::log(label[1] / n));
    EXPECT_NEAR(s.normalised, std::max(0.0, expected) / entropy, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(ignored_in_all, 0);
}

TEST(ToolAcquirer, TheScoreIsOneWhereTheSilhouetteAndItsBandShareNoColour) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  const kinematics::PsmFk fk = scene.fk(0);
  const cv::Mat inside = acquirer.silhouette(cam, trueHandEye(), fk);
  cv::Mat two(cam.height, cam.width, CV_16UC1, cv::Scalar(7));
  two.setTo(300, inside);
  const SilhouetteScore s = acquirer.score(cam, two, trueHandEye(), fk);
  EXPECT_EQ(s.silhouette_px, cv::countNonZero(inside));
  EXPECT_NEAR(s.normalised, 1.0, 1e-3);  // less the (2 - 1) / 2 of two bins
  const cv::Mat one(cam.height, cam.width, CV_16UC1, cv::Scalar(7));
  EXPECT_NEAR(acquirer.score(cam, one, trueHandEye(), fk).score, 0.0, 1e-9);
}

/// Intersection over union of two masks.
double iou(const cv::Mat& a, const cv::Mat& b) {
  const int both = cv::countNonZero(a & b);
  const int either = cv::countNonZero(a | b);
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// A tool entering the view: a sliver of it at the border (as the simulator's seed 1 starts,
// docs/tracking.md), 120-400 px in view at the scoring size, in the full-size image.
struct Sliver {
  Pose truth = Pose::Identity();
  cv::Mat truth_mask;  ///< at the scoring size
  cv::Mat image;       ///< full size
  double side = 1.0;   ///< +1: at the right border, -1: at the left
};

Sliver sliverAtTheBorder(const Scene& scene, const ToolAcquirer& acquirer,
                         const camera::CameraModel& cam, const kinematics::PsmFk& fk, int k) {
  // The tests' hand-eye moved sideways in the camera frame, away from the image's centre,
  // until 120-400 px of the tool are in view.
  Sliver out;
  out.truth = trueHandEye();
  out.truth_mask = acquirer.silhouette(cam, out.truth, fk);
  const cv::Moments m = cv::moments(out.truth_mask, true);
  EXPECT_GT(m.m00, 0.0);
  out.side = m.m10 / m.m00 > 0.5 * cam.width ? 1.0 : -1.0;
  for (int step = 0; step < 400 && cv::countNonZero(out.truth_mask) > 400; ++step) {
    Pose shift = Pose::Identity();
    shift.translation() = Vec3(out.side * 0.0005, 0.0, 0.0);
    out.truth = shift * out.truth;
    out.truth_mask = acquirer.silhouette(cam, out.truth, fk);
  }
  const int sliver_px = cv::countNonZero(out.truth_mask);
  EXPECT_GE(sliver_px, 120);
  EXPECT_LE(sliver_px, 400);
  out.image = scene.image(testRig().left, out.truth, fk, k);
  return out;
}

/// Of six searches from 15 mm / 8 degrees off the sliver's hand-eye, those whose candidate the
/// tracker takes (detail::chooseAcquisition) overlapping the truth's silhouette by half or more.
int sliverFoundIn(const ToolAcquirer& acquirer, const Sliver& sliver, const cv::Mat& image,
                  const camera::CameraModel& cam, const kinematics::PsmFk& fk, const char* name) {
  const HandEyeTrackerOptions tracker;  // its acceptance of a search's result
  cv::Mat small;
  cv::resize(image, small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
  const cv::Mat bins = colourBins(small);
  std::mt19937 rng(5);
  int found = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Vec6 x;
    x << test::randomUnit(rng) * 0.015, test::randomUnit(rng) * (8.0 * M_PI / 180.0);
    const Pose calib = sliver.truth * geometry::se3Exp(x);
    const ToolAcquisitionResult a = acquirer.acquire(cam, bins, calib, fk);
    // What the tracker takes, the calibration its estimate.
    const ToolAcquisitionCandidate* taken = detail::chooseAcquisition(
        a, acquirer.score(cam, bins, calib, fk), TrackStatus::kInitialising, tracker.acquisition);
    const double overlap =
        taken == nullptr ? 0.0
                         : iou(acquirer.silhouette(cam, taken->T_cam_base, fk), sliver.truth_mask);
    const SilhouetteScore& shown = taken == nullptr ? a.best : taken->score;
    std::printf("trial %d, %s: %s, %d px in view (truth %d), score %.2f, IoU with the truth %.2f\n",
                trial, name,
                taken == nullptr            ? "none taken"
                : taken == &a.candidates[0] ? "nats chain's"
                                            : "share chain's",
                shown.silhouette_px, cv::countNonZero(sliver.truth_mask), shown.normalised,
                overlap);
    found += overlap >= 0.5 ? 1 : 0;
  }
  return found;
}

// The sliver beside grey distractors of the tool's metal's colour (the simulator's pegs). With
// the region score the uniform hypotheses find it as well as the anchored ones do (a silhouette
// partly on the sliver already scores, where the sum of log-odds did not): both are checked.
TEST(ToolAcquirer, FindsASliverAtTheBorderWithAnchoredHypotheses) {
  const Scene scene;
  const ToolAcquisitionOptions anchored;
  ToolAcquisitionOptions uniform = anchored;
  uniform.anchored_share = 0.0;
  const ToolAcquirer with_anchors(scene.tool().parts, anchored);
  const ToolAcquirer without(scene.tool().parts, uniform);
  const camera::CameraModel cam = scoringCamera(testRig().left, anchored);
  const kinematics::PsmFk fk = scene.fk(0);
  const Sliver sliver = sliverAtTheBorder(scene, with_anchors, cam, fk, 0);
  cv::Mat image = sliver.image.clone();
  for (int i = 0; i < 5; ++i) {
    const cv::Point centre(120 + 120 * i, 150 + 60 * (i % 3));
    cv::circle(image, centre, 14, cv::Scalar(112, 110, 108), cv::FILLED);
  }
  EXPECT_GE(sliverFoundIn(with_anchors, sliver, image, cam, fk, "anchored"), 5);
  EXPECT_GE(sliverFoundIn(without, sliver, image, cam, fk, "uniform "), 5);
}

// The sliver beside a large dark region of the shaft's grey (a margin beyond the board, a shaft
// near the lens): a large silhouette lying half on it earns more nats against the whole image
// than one on the sliver, so the search by nats alone ends there; the chain by the share of the
// labelling explained (search_scale) finds the sliver (docs/tracking.md).
TEST(ToolAcquirer, FindsASliverBesideALargeDarkRegion) {
  const Scene scene;
  const ToolAcquisitionOptions options;
  ToolAcquisitionOptions nats_only = options;
  nats_only.search_scale = 1e-9;  // the share chain then stays at the prior
  const ToolAcquirer acquirer(scene.tool().parts, options);
  const ToolAcquirer by_nats(scene.tool().parts, nats_only);
  const camera::CameraModel cam = scoringCamera(testRig().left, options);
  const kinematics::PsmFk fk = scene.fk(0);
  const Sliver sliver = sliverAtTheBorder(scene, acquirer, cam, fk, 0);
  // A third of the image on the side away from the sliver, in the shaft's dark grey with noise.
  cv::Mat image = sliver.image.clone();
  const int third = image.cols / 3;
  cv::Mat dark = image(cv::Rect(sliver.side > 0.0 ? 0 : image.cols - third, 0, third, image.rows));
  cv::randu(dark, cv::Scalar::all(22), cv::Scalar::all(48));
  const int with_share = sliverFoundIn(acquirer, sliver, image, cam, fk, "both chains");
  const int nats = sliverFoundIn(by_nats, sliver, image, cam, fk, "nats only  ");
  std::printf("found in %d of 6 with both chains, %d by nats alone\n", with_share, nats);
  EXPECT_GE(with_share, 5);
  EXPECT_LT(nats, with_share);
}

TEST(ToolAcquirer, FindsNothingWhereNoToolIs) {
  const Scene scene;
  const ToolAcquirer acquirer(scene.tool().parts);
  const camera::CameraModel cam = scoringCamera(testRig().left, acquirer.options());
  // Tissue-red noise, and a black frame: no silhouette stands out from its band.
  cv::Mat tissue(cam.height, cam.width, CV_8UC3);
  cv::randu(tissue, cv::Scalar(40, 40, 120), cv::Scalar(90, 90, 220));
  const cv::Mat black(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  const HandEyeTrackerOptions tracker;
  for (const cv::Mat& image : {tissue, black}) {
    const ToolAcquisitionResult a =
        acquirer.acquire(cam, colourBins(image), test::calibratedHandEye(), scene.fk(0));
    // The best of 1,241 hypotheses on noise gains a little (a tool's silhouette: 0.6-0.95).
    EXPECT_LT(a.best.normalised, 0.1);
    EXPECT_LT(a.best.normalised, tracker.acquisition.min_score);
  }
  // On the black frame no hypothesis scores above 0: no iterations, the prior the one candidate.
  const ToolAcquisitionResult none =
      acquirer.acquire(cam, colourBins(black), test::calibratedHandEye(), scene.fk(0));
  EXPECT_EQ(none.candidates.size(), 1U);
  EXPECT_EQ(none.hypotheses, acquirer.options().samples + 2);
  EXPECT_TRUE(none.T_cam_base.isApprox(test::calibratedHandEye()));
}

TEST(ToolAcquirer, DeterministicAndChecked) {
  const Scene scene;
  ToolAcquisitionOptions options;
  options.samples = 100;
  options.iterations = 2;
  const ToolAcquirer acquirer(scene.tool().parts, options);
  const camera::CameraModel cam = scoringCamera(testRig().left, options);
  const cv::Mat bins = sceneBins(scene, cam, 0);
  const ToolAcquisitionResult a =
      acquirer.acquire(cam, bins, test::calibratedHandEye(), scene.fk(0));
  const ToolAcquisitionResult b =
      acquirer.acquire(cam, bins, test::calibratedHandEye(), scene.fk(0));
  EXPECT_EQ(a.T_cam_base.matrix(), b.T_cam_base.matrix());
  EXPECT_EQ(a.best.score, b.best.score);
  // A bin image of another size or type.
  EXPECT_THROW((void)acquirer.acquire(cam, cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)),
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
  bad.search_scale = 0.0;
  EXPECT_NE(testing::errorOf([&] { bad.validate(); }).find("search_scale"), std::string::npos);
  bad = {};
  bad.max_rotation_rad = 2.0;
  EXPECT_THROW(ToolAcquirer(scene.tool().parts, bad), Error);
  EXPECT_THROW(ToolAcquirer({}, options), Error);
}

}  // namespace
}  // namespace sarpd::tracking

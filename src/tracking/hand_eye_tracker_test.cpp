// The tracker end to end on synthetic frames (tracking_test_scene.hpp): a needle driver moving in
// front of a barrel-distorted camera whose calibrated hand-eye is 8 mm / 4 deg off (15 mm /
// 8 deg for the acquisition). The simulator's own images are tested through the pipeline
// (sim_pipeline_test) and `sarpd track` (tests/cli/track.sh).

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracking_test_scene.hpp"

namespace sarpd::tracking {
namespace {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;
using test::calibratedHandEye;
using test::Scene;
using test::testRig;
using test::trueHandEye;

/// Locked on: tracking, or tracking while the tip's uncertainty is above the bound (the label
/// differs, the tracker's work does not).
bool locked(TrackStatus s) {
  return s == TrackStatus::kTracking || s == TrackStatus::kUncertain;
}

TEST(HandEyeTracker, CorrectsTheCalibrationInBothModes) {
  const Scene scene;
  for (const TrackingEyes eyes : {TrackingEyes::kStereo, TrackingEyes::kMono}) {
    HandEyeTrackerOptions options;
    options.images.eyes = eyes;
    HandEyeTracker tracker(testRig(), {scene.tool()}, options);
    const double before = scene.tipError(calibratedHandEye(), 0);
    ASSERT_GT(before, 0.006);
    double sum = 0.0;
    int counted = 0;
    int tracking = 0;
    int locked_frames = 0;
    for (int k = 0; k < 75; ++k) {
      const std::vector<ToolTrackResult> r = scene.track(tracker, k);
      ASSERT_EQ(r.size(), 1U);
      EXPECT_EQ(r[0].problem, TrackProblem::kNone) << r[0].problemText();
      if (k >= 30) {  // from 1 s on, as the figures
        sum += scene.tipError(r[0].T_cam_base, k);
        ++counted;
        tracking += r[0].status == TrackStatus::kTracking ? 1 : 0;
        locked_frames += locked(r[0].status) ? 1 : 0;
      }
    }
    const double mean = sum / counted;
    std::printf(
        "%s: tip error %.2f mm from 1 s (calibration %.2f mm), locked %d / %d (tracking %d, the "
        "rest uncertain)\n",
        eyes == TrackingEyes::kStereo ? "stereo" : "mono", 1e3 * mean, 1e3 * before, locked_frames,
        counted, tracking);
    // The simulator's peg transfer gives well under 1 mm (docs/tracking.md); this scene's
    // synthetic look and open jaws leave the depth less well seen: a bound at a quarter of the
    // calibration's error.
    EXPECT_LT(mean, 0.25 * before);
    EXPECT_EQ(locked_frames, counted);
    EXPECT_GT(tracker.results()[0].confidence, 0.5);
  }
}

// With the calibration 15 mm / 8 degrees off, the keypoints' windows may miss the tool, and
// their wrong matches lead the EKF astray: the region-based search (tool_acquisition.hpp) finds
// it. One such calibration, found among ten random ones (in four of the others the windows
// alone reach 1-3 mm here and the search is not run; in two, wrong matches are confirmed as
// tracking and the search is not run either: docs/tracking.md).
TEST(HandEyeTracker, TheSearchFindsAToolTheWindowsMiss) {
  struct Case {
    Vec6 x;  // the calibration: truth * Exp(x)
    int first_frame;
  };
  const std::vector<Case> cases{
      {(Vec6() << -0.012187, 0.007901, -0.003748, -0.095930, 0.101107, -0.008387).finished(), 20}};
  for (const Case& c : cases) {
    const Pose calib = trueHandEye() * geometry::se3Exp(c.x);
    ASSERT_NEAR(c.x.head<3>().norm(), 0.015, 1e-5);
    ASSERT_NEAR(c.x.tail<3>().norm(), 8.0 * M_PI / 180.0, 1e-5);
    cv::theRNG().state = 7;  // the background's texture
    const Scene scene(calib);
    for (const bool acquisition : {false, true}) {
      cv::theRNG().state = 7;  // the images' noise
      HandEyeTrackerOptions options;
      options.acquisition.enabled = acquisition;
      HandEyeTracker tracker(testRig(), {scene.tool()}, options);
      double sum = 0.0;
      int counted = 0;
      int acquired = 0;
      for (int f = 0; f < 60; ++f) {
        const int k = c.first_frame + f;
        const std::vector<ToolTrackResult> r = scene.track(tracker, k);
        acquired += r[0].acquired ? 1 : 0;
        // The acquired hand-eye is drawn at once, not the calibration it beat.
        if (r[0].acquired) {
          EXPECT_EQ(r[0].status, TrackStatus::kInitialising);
          EXPECT_LT(scene.tipError(r[0].T_cam_base, k), 0.3 * scene.tipError(calib, k));
        }
        if (f >= 30) {
          sum += scene.tipError(r[0].T_cam_base, k);
          ++counted;
        }
      }
      const double mean = sum / counted;
      std::printf("from frame %d, search %s: tip error %.2f mm from 1 s, %d hand-eyes taken\n",
                  c.first_frame, acquisition ? "on" : "off", 1e3 * mean, acquired);
      if (acquisition) {
        EXPECT_LT(mean, 0.0015);
        EXPECT_GE(acquired, 1);
        EXPECT_TRUE(locked(tracker.results()[0].status));
      } else {
        EXPECT_GT(mean, 0.005);  // what the search is there for
        EXPECT_EQ(acquired, 0);
      }
    }
  }
}

// On the wall clock the searches may take only a share of the tracker's time: after one, the
// next waits for frame stamps t (1 - share) / share later, t the search's wall-clock time. A
// search takes milliseconds, so at a share of 1e-6 the wait is far beyond this second of frames.
// Black frames: the tool is never found, so without the share it is searched every 0.1 s (every
// fourth frame: three frames of these stamps are 1 ns short of it), 7 times in the second.
TEST(HandEyeTracker, TheSearchesKeepToTheirShareOfTheTime) {
  const Scene scene;
  for (const double share : {0.0, 1e-6}) {
    HandEyeTrackerOptions options;
    options.acquisition.max_share = share;
    HandEyeTracker tracker(testRig(), {scene.tool()}, options);
    int searches = 0;
    for (int k = 0; k < 30; ++k)
      searches += scene.track(tracker, k, true)[0].acquisition_score ? 1 : 0;
    if (share == 0.0)
      EXPECT_GE(searches, 6);
    else
      EXPECT_EQ(searches, 1);
  }
}

// Started 15 mm / 8 degrees off, the EKF keeps what it learned from keypoints linearised far
// from the truth; solving again over the window of the last frames' keypoints (hand_eye_window.hpp)
// lets it go. The window is shortened here (a frame every 0.1 s, solves from 0.5 s of them) to
// fit the scene's 3 s.
TEST(HandEyeTracker, TheWindowSolveCorrectsWhatTheEkfLearnedFarOff) {
  cv::theRNG().state = 3;  // the background's texture
  const Scene scene(calibratedHandEye(0.015, 8.0));
  double tip_on = 0.0;
  double tip_off = 0.0;
  for (const bool window : {false, true}) {
    cv::theRNG().state = 3;  // the images' noise
    HandEyeTrackerOptions options;
    options.window.enabled = window;
    options.window.solve.frame_interval_s = 0.1;
    options.window.solve.min_frames = 5;
    options.window.interval_s = 0.5;
    HandEyeTracker tracker(testRig(), {scene.tool()}, options);
    double sum = 0.0;
    int counted = 0;
    int solved = 0;
    for (int k = 0; k < 90; ++k) {
      const std::vector<ToolTrackResult> r = scene.track(tracker, k);
      solved += r[0].window_solved ? 1 : 0;
      if (k >= 30) {
        sum += scene.tipError(r[0].T_cam_base, k);
        ++counted;
      }
    }
    const double mean = sum / counted;
    std::printf("window solve %s: tip error %.2f mm from 1 s, %d solutions taken\n",
                window ? "on" : "off", 1e3 * mean, solved);
    (window ? tip_on : tip_off) = mean;
    if (window) {
      EXPECT_GE(solved, 2);
      EXPECT_TRUE(locked(tracker.results()[0].status));
    } else {
      EXPECT_EQ(solved, 0);
    }
  }
  EXPECT_LT(tip_on, 0.001);
  EXPECT_LT(tip_on, 0.6 * tip_off);
}

TEST(HandEyeTracker, LostWhenTheViewGoesBlackAndBackWhenItReturns) {
  const Scene scene;
  HandEyeTracker tracker(testRig(), {scene.tool()});
  for (int k = 0; k < 45; ++k)
    (void)scene.track(tracker, k);
  ASSERT_TRUE(locked(tracker.results()[0].status));
  // 2 s of black frames: lost within lost_after_s, the hand-eye kept from then on.
  int lost_at = -1;
  Pose before = Pose::Identity();
  for (int k = 45; k < 105; ++k) {
    const std::vector<ToolTrackResult> r = scene.track(tracker, k, true);
    if (lost_at < 0 && r[0].status == TrackStatus::kLost) {
      lost_at = k;
      before = r[0].T_cam_base;
    }
  }
  ASSERT_GE(lost_at, 0);
  EXPECT_LE(lost_at - 45, 10);  // 0.25 s + the frames that still counted
  EXPECT_EQ(tracker.results()[0].status, TrackStatus::kLost);
  EXPECT_LT((tracker.results()[0].T_cam_base.translation() - before.translation()).norm(), 1e-9);
  // The view returns: tracking again within 1 s.
  int back_at = -1;
  for (int k = 105; k < 135; ++k) {
    const std::vector<ToolTrackResult> r = scene.track(tracker, k);
    if (locked(r[0].status)) {
      back_at = k;
      break;
    }
  }
  ASSERT_GE(back_at, 0);
  EXPECT_LE(back_at - 105, 30);
  EXPECT_LT(scene.tipError(tracker.results()[0].T_cam_base, back_at),
            0.25 * scene.tipError(calibratedHandEye(), back_at));
}

// The label follows the tip's uncertainty under the EKF's covariance: uncertain above the bound,
// tracking at or below it, and the uncertainty falls as the lock gathers measurements.
TEST(HandEyeTracker, ALockIsUncertainWhileItsTipIsNotPinnedDown) {
  const Scene scene;
  HandEyeTrackerOptions options;
  HandEyeTracker tracker(testRig(), {scene.tool()}, options);
  std::optional<double> first_sigma;
  double last_sigma = 0.0;
  int uncertain = 0;
  int tracking = 0;
  for (int k = 0; k < 75; ++k) {
    const ToolTrackResult r = scene.track(tracker, k)[0];
    ASSERT_TRUE(r.tip_sigma_m.has_value()) << k;
    // The measurement noise follows the window's residuals within its bounds.
    EXPECT_GE(r.sigma_pixel_px, options.window.sigma_pixel_min_px) << k;
    EXPECT_LE(r.sigma_pixel_px, options.window.sigma_pixel_max_px) << k;
    if (!locked(r.status)) continue;
    if (!first_sigma) first_sigma = *r.tip_sigma_m;
    last_sigma = *r.tip_sigma_m;
    if (r.status == TrackStatus::kUncertain) {
      ++uncertain;
      EXPECT_GT(*r.tip_sigma_m, options.status.max_tip_sigma_m) << k;
    } else {
      ++tracking;
      EXPECT_LE(*r.tip_sigma_m, options.status.max_tip_sigma_m) << k;
    }
  }
  ASSERT_TRUE(first_sigma.has_value());
  // Mono (the default): the depth is weakly seen, so the lock firms up slowly.
  std::printf(
      "mono: tip sigma %.3f mm at the lock, %.3f mm after 2.5 s; %d frames uncertain, "
      "%d tracking\n",
      1e3 * *first_sigma, 1e3 * last_sigma, uncertain, tracking);
  EXPECT_GT(uncertain, 0);  // a fresh lock is not yet trusted
  EXPECT_LT(last_sigma, 0.5 * *first_sigma);
  // A bound no lock exceeds labels every locked frame tracking; the estimates are the same.
  HandEyeTrackerOptions loose = options;
  loose.status.max_tip_sigma_m = 1.0;
  HandEyeTracker a(testRig(), {scene.tool()}, options);
  HandEyeTracker b(testRig(), {scene.tool()}, loose);
  for (int k = 0; k < 40; ++k) {
    const auto [ra, rb] = scene.trackBoth(a, b, k, 100 + k);
    EXPECT_NE(rb.status, TrackStatus::kUncertain);
    EXPECT_TRUE(ra.T_cam_base.isApprox(rb.T_cam_base, 1e-12)) << k;
  }
  HandEyeTrackerOptions crossed = options;
  crossed.window.sigma_pixel_max_px = 1.0;  // below the minimum
  try {
    HandEyeTracker bad(testRig(), {scene.tool()}, crossed);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("window.sigma_pixel_max_px"), std::string::npos)
        << e.what();
  }
  loose.status.max_tip_sigma_m = 0.0;
  try {
    HandEyeTracker bad(testRig(), {scene.tool()}, loose);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("status.max_tip_sigma_m"), std::string::npos) << e.what();
  }
}

// A lock the image does not bear out is not labelled tracking: when the view goes black, the
// tracker keeps its status for lost_after_s (the keypoints may be missed for a frame or two), but
// the silhouette at the estimate stands out from nothing, so the label is uncertain from the
// first such frame. With the check off, the same frames are labelled tracking.
TEST(HandEyeTracker, ALockTheImageDoesNotBearOutIsNotTracking) {
  const Scene scene;
  HandEyeTrackerOptions options;
  options.status.max_tip_sigma_m = 1.0;  // the tip's uncertainty is not what is tested here
  HandEyeTrackerOptions unchecked = options;
  unchecked.status.min_silhouette_score = 0.0;
  HandEyeTracker checked_tracker(testRig(), {scene.tool()}, options);
  HandEyeTracker unchecked_tracker(testRig(), {scene.tool()}, unchecked);
  for (int k = 0; k < 45; ++k) {
    const auto [a, b] = scene.trackBoth(checked_tracker, unchecked_tracker, k, 300 + k);
    EXPECT_TRUE(a.T_cam_base.isApprox(b.T_cam_base, 1e-12)) << k;  // the label only
    if (a.status != TrackStatus::kTracking) continue;
    ASSERT_TRUE(a.silhouette.has_value()) << k;
    EXPECT_GE(a.silhouette->normalised, options.status.min_silhouette_score) << k;
  }
  ASSERT_EQ(checked_tracker.results()[0].status, TrackStatus::kTracking);
  ASSERT_EQ(unchecked_tracker.results()[0].status, TrackStatus::kTracking);
  const ToolTrackResult a = scene.track(checked_tracker, 45, true)[0];
  const ToolTrackResult b = scene.track(unchecked_tracker, 45, true)[0];
  ASSERT_TRUE(a.silhouette.has_value());
  EXPECT_LT(a.silhouette->normalised, options.status.min_silhouette_score);
  EXPECT_EQ(a.status, TrackStatus::kUncertain);
  EXPECT_EQ(b.status, TrackStatus::kTracking);

  options.status.min_silhouette_score = 1.5;
  EXPECT_EQ(testing::errorOf([&] { options.validate(); }),
            "HandEyeTrackerOptions.status.min_silhouette_score: must be in [0, 1], got 1.5");
}

// A moving endoscope (issue 31): from frame 40 the camera turns 0.3 deg and moves 0.2 mm a frame
// (9 deg / 6 mm over a second, a re-framing at surgical speed). Told each frame's motion, the
// tracker keeps its lock in each frame's own camera; not told, it loses what it had learnt.
TEST(HandEyeTracker, ToldTheCameraMotionItTracksWhileTheCameraMoves) {
  const Scene scene;
  const camera::StereoRig rig = testRig();
  Vec6 step;
  step << 0.0002, 0.0, 0.0, 0.0, 0.3 * M_PI / 180.0, 0.0;
  const Pose T_step = geometry::se3Exp(step);  // T_camnew_camold, each frame
  double told_error = 0.0;
  double untold_error = 0.0;
  for (const bool told : {true, false}) {
    HandEyeTracker tracker(testRig(), {scene.tool()});
    Pose T_cam_camref = Pose::Identity();
    double sum = 0.0;
    int counted = 0;
    for (int k = 0; k < 70; ++k) {
      if (k >= 40) {
        T_cam_camref = T_step * T_cam_camref;
        if (told) tracker.cameraMoved(T_step);
      }
      const kinematics::PsmFk f = scene.fk(k);
      const Pose T_true = T_cam_camref * trueHandEye();
      const std::vector<ToolObservation> obs{{f}};
      const auto r = tracker.track(static_cast<std::int64_t>(k) * 33'333'333,
                                   scene.image(rig.left, T_true, f, k),
                                   scene.image(rig.right, rig.T_right_left * T_true, f, k), obs);
      if (k >= 45) {
        const Vec3 p = f.T_base_tip().translation();
        sum += (r[0].T_cam_base * p - T_true * p).norm();
        ++counted;
      }
    }
    (told ? told_error : untold_error) = sum / counted;
    if (told) {
      EXPECT_TRUE(
          tracker.tool(0).T_cam_base_calib.isApprox(T_cam_camref * calibratedHandEye(), 1e-9));
    }
  }
  std::printf("while the camera moves: tip error %.2f mm told, %.2f mm not told\n",
              1e3 * told_error, 1e3 * untold_error);
  EXPECT_LT(told_error, 0.002);
  EXPECT_LT(told_error, 0.5 * untold_error);
  HandEyeTracker tracker(testRig(), {scene.tool()});
  Pose nan = T_step;
  nan.translation().x() = std::nan("");
  EXPECT_THROW(tracker.cameraMoved(nan), Error);
}

TEST(HandEyeTracker, NoDriftOnAStaticScene) {
  const Scene scene;
  HandEyeTracker tracker(testRig(), {scene.tool()});
  for (int k = 0; k < 60; ++k)
    (void)scene.track(tracker, k);
  // The tool stops: frame 60's joints from now on (new noise each frame).
  const camera::StereoRig rig = testRig();
  const kinematics::PsmFk f = scene.fk(60);
  const double start = scene.tipError(tracker.results()[0].T_cam_base, 60);
  double worst = 0.0;
  for (int k = 60; k < 150; ++k) {
    const std::vector<ToolObservation> obs{{f}};
    const auto r = tracker.track(
        static_cast<std::int64_t>(k) * 33'333'333, scene.image(rig.left, trueHandEye(), f, k),
        scene.image(rig.right, rig.T_right_left * trueHandEye(), f, k), obs);
    worst = std::max(worst, scene.tipError(r[0].T_cam_base, 60));
  }
  // The same picture over and over: the overlay may settle, it must not walk away.
  EXPECT_LT(worst, start + 0.0005);
  EXPECT_LT(worst, 0.003);
}

TEST(HandEyeTracker, BadInputIsAProblemNotACrash) {
  const Scene scene;
  HandEyeTrackerOptions options;
  options.images.eyes = TrackingEyes::kStereo;
  HandEyeTracker tracker(testRig(), {scene.tool()}, options);
  for (int k = 0; k < 40; ++k)
    (void)scene.track(tracker, k);
  ASSERT_TRUE(locked(tracker.results()[0].status));
  const Pose good = tracker.results()[0].T_cam_base;
  const camera::StereoRig rig = testRig();
  const kinematics::PsmFk f = scene.fk(40);
  const cv::Mat left = scene.image(rig.left, trueHandEye(), f, 40);
  const cv::Mat right = scene.image(rig.right, rig.T_right_left * trueHandEye(), f, 40);
  std::int64_t stamp = 40 * 33'333'333LL;
  const auto once = [&](const cv::Mat& l, const cv::Mat& r, std::vector<ToolObservation> obs) {
    stamp += 33'333'333;
    return tracker.track(stamp, l, r, obs)[0];
  };
  cv::Mat small;
  cv::resize(left, small, cv::Size(640, 480));
  EXPECT_EQ(once(small, right, {{f}}).problemText(),
            "left image is 640x480, the calibration's is 720x576");
  EXPECT_EQ(once(cv::Mat(), right, {{f}}).problemText(), "left image is empty");
  EXPECT_EQ(once(cv::Mat(576, 720, CV_16UC1, cv::Scalar(0)), right, {{f}}).problemText(),
            "left image is not 8-bit BGR or grey");
  // A grey camera's pair (mono8) is measured as it is.
  cv::Mat grey_left, grey_right;
  cv::cvtColor(left, grey_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, grey_right, cv::COLOR_BGR2GRAY);
  const ToolTrackResult grey = once(grey_left, grey_right, {{f}});
  EXPECT_EQ(grey.problem, TrackProblem::kNone) << grey.problemText();
  EXPECT_GT(grey.used, 0U);
  // A bad right image: measured in the left one only.
  const ToolTrackResult r = once(left, small, {{f}});
  EXPECT_EQ(r.problemText(),
            "right image is 640x480, the calibration's is 720x576 (left image only)");
  EXPECT_GT(r.used, 0U);
  EXPECT_EQ(once(left, right, {}).problemText(), "no joints for this frame");
  EXPECT_EQ(once(left, right, {{std::nullopt}}).problemText(), "no joints for this frame");
  kinematics::PsmFk nan = f;
  nan.T_base_link[3](0, 3) = std::nan("");
  EXPECT_EQ(once(left, right, {{nan}}).problemText(), "joints not finite");
  // Through all that the hand-eye stayed; good input tracks again.
  EXPECT_LT((tracker.results()[0].T_cam_base.translation() - good.translation()).norm(), 3e-4);
  const ToolTrackResult back = once(left, right, {{f}});
  EXPECT_EQ(back.problem, TrackProblem::kNone);
  EXPECT_GT(back.used, 3U);
}

TEST(HandEyeTracker, ConstructionChecks) {
  const Scene scene;
  EXPECT_THROW(HandEyeTracker(testRig(), {}), Error);
  TrackerTool no_keypoints = scene.tool();
  no_keypoints.keypoints.clear();
  EXPECT_THROW(HandEyeTracker(testRig(), {no_keypoints}), Error);
  HandEyeTrackerOptions options;
  options.matching.search_radius_max_px = 2;  // below the minimum
  try {
    HandEyeTracker t(testRig(), {scene.tool()}, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("search_radius_max_px"), std::string::npos) << e.what();
  }
  options = {};
  options.status.lost_after_s = -1.0;
  EXPECT_THROW(HandEyeTracker(testRig(), {scene.tool()}, options), Error);
  options = {};
  options.acquisition.max_share = 1.5;
  try {
    HandEyeTracker t(testRig(), {scene.tool()}, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("acquisition.max_share"), std::string::npos) << e.what();
  }
  // Each error names its stage's field; a nested struct's own error follows its field.
  options = {};
  options.acquisition.min_pixels = 0;
  try {
    options.validate();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "HandEyeTrackerOptions.acquisition.min_pixels: must be in [1, 1000000], got 0");
  }
  options = {};
  options.acquisition.share_min_score = -1.0;
  EXPECT_EQ(testing::errorOf([&] { options.validate(); }),
            "HandEyeTrackerOptions.acquisition.share_min_score: must be in (-1, 1], got -1");
  options = {};
  options.acquisition.max_ignored_share = 1.5;
  EXPECT_EQ(testing::errorOf([&] { options.validate(); }),
            "HandEyeTrackerOptions.acquisition.max_ignored_share: must be in [0, 1], got 1.5");
  options = {};
  options.acquisition.lost_min_view_share = -0.1;
  EXPECT_EQ(testing::errorOf([&] { options.validate(); }),
            "HandEyeTrackerOptions.acquisition.lost_min_view_share: must be in [0, 1], got -0.1");
  options = {};
  options.ekf.model.gate_chi2 = -1.0;
  try {
    options.validate();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("HandEyeTrackerOptions.ekf.model: HandEyeEkfOptions.", 0),
              0U)
        << e.what();
  }
  // Before any frame: the calibration, initialising.
  const HandEyeTracker fresh(testRig(), {scene.tool()});
  EXPECT_EQ(fresh.results()[0].status, TrackStatus::kInitialising);
  EXPECT_TRUE(fresh.results()[0].T_cam_base.isApprox(calibratedHandEye()));
}

}  // namespace
}  // namespace sarpd::tracking

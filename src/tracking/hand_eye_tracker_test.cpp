// The tracker end to end on synthetic frames: a needle driver moving in front of a barrel-distorted
// camera whose calibrated hand-eye is 8 mm / 4 deg off. The "camera" images are drawn with the
// TRUE hand-eye and a look of their own (a dark shaft, a brighter wrist, a textured red
// background, blur and noise), not the templates' grey shading. The simulator's own images are
// tested through the pipeline (sim_pipeline_test) and `sarpd track` (tests/cli/track.sh).

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::tracking {
namespace {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

camera::StereoRig testRig() {
  camera::StereoRig rig;
  rig.left.width = 720;
  rig.left.height = 576;
  rig.left.K = {800.0, 800.0, 360.0, 288.0};
  rig.left.D = camera::Distortion::plumbBob(-0.25, 0.12, 0.0, 0.0, 0.0);
  rig.right = rig.left;
  rig.T_right_left.translation() = Vec3(-0.0055, 0.0, 0.0);
  return rig;
}

/// The true hand-eye of the dataset's PSM1 (its base beside and above the camera).
Pose trueHandEye() {
  Pose T = Pose::Identity();
  T.linear() << 0.8716, 0.0, 0.4903, 0.0, -1.0, 0.0, 0.4903, 0.0, -0.8716;
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  T.translation() = Vec3(0.09, 0.0, -0.05);
  return T;
}

/// 8 mm / 4 deg off the truth, in a fixed direction.
Pose calibratedHandEye() {
  Vec6 x;
  x << Vec3(0.6, -0.5, 0.62).normalized() * 0.008,
      Vec3(-0.3, 0.8, 0.5).normalized() * (4.0 * M_PI / 180.0);
  return geometry::se3Exp(x) * trueHandEye();
}

class Scene {
 public:
  Scene()
      : psm_(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")),
        tool_(makeTrackerTool("PSM1", psm_.tool().geometry, calibratedHandEye())),
        raster_(tool_.parts) {
    std::mt19937 rng(3);
    // A smooth red-brown texture: low-pass noise, so it has gradients of its own.
    cv::Mat noise(576 / 8, 720 / 8, CV_32FC1);
    cv::randn(noise, 0.0, 1.0);
    cv::resize(noise, noise, cv::Size(720, 576), 0, 0, cv::INTER_CUBIC);
    background_ = cv::Mat(576, 720, CV_8UC3);
    for (int y = 0; y < 576; ++y) {
      for (int x = 0; x < 720; ++x) {
        const float n = 20.0F * noise.at<float>(y, x);
        background_.at<cv::Vec3b>(y, x) =
            cv::Vec3b(cv::saturate_cast<uchar>(70 + n), cv::saturate_cast<uchar>(80 + n),
                      cv::saturate_cast<uchar>(170 + n));
      }
    }
  }

  /// Joints at frame k: a slow sweep of the outer joints and the wrist (30 Hz).
  [[nodiscard]] kinematics::PsmJoints joints(int k) const {
    const double t = k / 30.0;
    return {0.10 + 0.04 * std::sin(0.9 * t), 0.02 * std::sin(1.3 * t), 0.16 + 0.01 * std::sin(t),
            0.3 * std::sin(0.7 * t),         0.3 * std::sin(1.1 * t),  0.2 * std::sin(0.8 * t)};
  }
  [[nodiscard]] kinematics::PsmFk fk(int k) const { return psm_.fk(joints(k), 0.3); }

  /// The camera's image of frame k through `T_eye_base` (the true pose for that eye).
  [[nodiscard]] cv::Mat image(const camera::CameraModel& camera, const Pose& T_eye_base,
                              const kinematics::PsmFk& fk, int k) const {
    cv::Mat out = background_.clone();
    const ToolRaster r = raster_.draw(camera, T_eye_base, fk);
    for (int y = 0; y < r.roi.height; ++y) {
      for (int x = 0; x < r.roi.width; ++x) {
        const int label = r.part.at<std::uint8_t>(y, x);
        if (label == 0) continue;
        const bool shaft = tool_.parts[static_cast<std::size_t>(label - 1)].cylinder.has_value();
        const int s = r.shade.at<std::uint8_t>(y, x);
        const auto v = static_cast<uchar>(shaft ? 20 + s / 8 : 90 + s / 2);
        out.at<cv::Vec3b>(y + r.roi.y, x + r.roi.x) = cv::Vec3b(v, v, v);
      }
    }
    cv::GaussianBlur(out, out, cv::Size(3, 3), 0.8);
    cv::Mat noise(out.size(), CV_16SC3);
    cv::randn(noise, 0.0, 4.0 + (k % 3));
    cv::Mat noisy;
    out.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(out, CV_8UC3);
    return out;
  }

  /// Tracks frame k (both eyes); `black` gives black images (an occlusion of the whole view).
  std::vector<ToolTrackResult> track(HandEyeTracker& tracker, int k, bool black = false) const {
    const kinematics::PsmFk f = fk(k);
    const camera::StereoRig rig = testRig();
    cv::Mat left = image(rig.left, trueHandEye(), f, k);
    cv::Mat right = image(rig.right, rig.T_right_left * trueHandEye(), f, k);
    if (black) {
      left.setTo(cv::Scalar::all(0));
      right.setTo(cv::Scalar::all(0));
    }
    const std::vector<ToolObservation> obs{{f}};
    return tracker.track(static_cast<std::int64_t>(k) * 33'333'333, left, right, obs);
  }

  /// The tip error (m) of a hand-eye at frame k.
  [[nodiscard]] double tipError(const Pose& T_cam_base, int k) const {
    const Vec3 p = fk(k).T_base_tip().translation();
    return (T_cam_base * p - trueHandEye() * p).norm();
  }

  [[nodiscard]] const TrackerTool& tool() const { return tool_; }

 private:
  kinematics::Psm psm_;
  TrackerTool tool_;
  ToolRasterizer raster_;
  cv::Mat background_;
};

TEST(HandEyeTracker, CorrectsTheCalibrationInBothModes) {
  const Scene scene;
  for (const TrackingEyes eyes : {TrackingEyes::kStereo, TrackingEyes::kMono}) {
    HandEyeTrackerOptions options;
    options.eyes = eyes;
    HandEyeTracker tracker(testRig(), {scene.tool()}, options);
    const double before = scene.tipError(calibratedHandEye(), 0);
    ASSERT_GT(before, 0.006);
    double sum = 0.0;
    int counted = 0;
    int tracking = 0;
    for (int k = 0; k < 75; ++k) {
      const std::vector<ToolTrackResult> r = scene.track(tracker, k);
      ASSERT_EQ(r.size(), 1U);
      EXPECT_TRUE(r[0].problem.empty()) << r[0].problem;
      if (k >= 30) {  // from 1 s on, as the figures
        sum += scene.tipError(r[0].T_cam_base, k);
        ++counted;
        tracking += r[0].status == TrackStatus::kTracking ? 1 : 0;
      }
    }
    const double mean = sum / counted;
    std::printf("%s: tip error %.2f mm from 1 s (calibration %.2f mm), tracked %d / %d\n",
                eyes == TrackingEyes::kStereo ? "stereo" : "mono", 1e3 * mean, 1e3 * before,
                tracking, counted);
    // The simulator's peg transfer gives well under 1 mm (docs/tracking.md); this scene's
    // synthetic look and open jaws leave the depth less well seen: a bound at a quarter of the
    // calibration's error.
    EXPECT_LT(mean, 0.25 * before);
    EXPECT_EQ(tracking, counted);
    EXPECT_GT(tracker.results()[0].confidence, 0.5);
  }
}

TEST(HandEyeTracker, LostWhenTheViewGoesBlackAndBackWhenItReturns) {
  const Scene scene;
  HandEyeTracker tracker(testRig(), {scene.tool()});
  for (int k = 0; k < 45; ++k)
    (void)scene.track(tracker, k);
  ASSERT_EQ(tracker.results()[0].status, TrackStatus::kTracking);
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
    if (r[0].status == TrackStatus::kTracking) {
      back_at = k;
      break;
    }
  }
  ASSERT_GE(back_at, 0);
  EXPECT_LE(back_at - 105, 30);
  EXPECT_LT(scene.tipError(tracker.results()[0].T_cam_base, back_at),
            0.25 * scene.tipError(calibratedHandEye(), back_at));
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
  options.eyes = TrackingEyes::kStereo;
  HandEyeTracker tracker(testRig(), {scene.tool()}, options);
  for (int k = 0; k < 40; ++k)
    (void)scene.track(tracker, k);
  ASSERT_EQ(tracker.results()[0].status, TrackStatus::kTracking);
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
  EXPECT_EQ(once(small, right, {{f}}).problem,
            "left image is 640x480, the calibration's is 720x576");
  EXPECT_EQ(once(cv::Mat(), right, {{f}}).problem, "left image is empty");
  cv::Mat grey;
  cv::cvtColor(left, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(once(grey, right, {{f}}).problem, "left image is not BGR 8-bit");
  // A bad right image: measured in the left one only.
  const ToolTrackResult r = once(left, small, {{f}});
  EXPECT_EQ(r.problem, "right image is 640x480, the calibration's is 720x576 (left image only)");
  EXPECT_GT(r.used, 0U);
  EXPECT_EQ(once(left, right, {}).problem, "no joints for this frame");
  EXPECT_EQ(once(left, right, {{std::nullopt}}).problem, "no joints for this frame");
  kinematics::PsmFk nan = f;
  nan.T_base_link[3](0, 3) = std::nan("");
  EXPECT_EQ(once(left, right, {{nan}}).problem, "joints not finite");
  // Through all that the hand-eye stayed; good input tracks again.
  EXPECT_LT((tracker.results()[0].T_cam_base.translation() - good.translation()).norm(), 3e-4);
  const ToolTrackResult back = once(left, right, {{f}});
  EXPECT_TRUE(back.problem.empty());
  EXPECT_GT(back.used, 3U);
}

TEST(HandEyeTracker, ConstructionChecks) {
  const Scene scene;
  EXPECT_THROW(HandEyeTracker(testRig(), {}), Error);
  TrackerTool no_keypoints = scene.tool();
  no_keypoints.keypoints.clear();
  EXPECT_THROW(HandEyeTracker(testRig(), {no_keypoints}), Error);
  HandEyeTrackerOptions options;
  options.search_radius_max_px = 2;  // below the minimum
  try {
    HandEyeTracker t(testRig(), {scene.tool()}, options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("search_radius_max_px"), std::string::npos) << e.what();
  }
  options = {};
  options.lost_after_s = -1.0;
  EXPECT_THROW(HandEyeTracker(testRig(), {scene.tool()}, options), Error);
  // Before any frame: the calibration, initialising.
  const HandEyeTracker fresh(testRig(), {scene.tool()});
  EXPECT_EQ(fresh.results()[0].status, TrackStatus::kInitialising);
  EXPECT_TRUE(fresh.results()[0].T_cam_base.isApprox(calibratedHandEye()));
}

}  // namespace
}  // namespace sarpd::tracking

// The window's robust solve on synthetic stereo keypoints and edge points of a tool-sized object
// over several frames, with noise and gross outliers; its cost; the frame store.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>

#include "tracking_test_util.hpp"

namespace sarpd::tracking {
namespace {

using test::calibrated;
using test::randomCorrection;
using test::randomUnit;
using test::testCamera;
using test::toolKeypoints;
using test::worstErrorMm;

/// A stereo pair: the left test camera and a right one 5 mm to its right.
std::vector<WindowEye> stereoEyes() {
  Pose T_right_left = Pose::Identity();
  T_right_left.translation() = Vec3(-0.005, 0.0, 0.0);
  return {{testCamera(), Pose::Identity()}, {testCamera(), T_right_left}};
}

/// `frames` frames of the tool at random configurations within 3 cm of the base origin, each
/// keypoint seen by both eyes through T_true with Gaussian noise, and per frame two edge points
/// (measured along a random normal only: their position along the edge is anywhere). A share
/// `outliers` of the measurements is moved 20 to 100 px.
std::vector<WindowMeasurement> windowFrames(const Pose& T_true, std::mt19937& rng, int frames,
                                            double noise_px, double outliers) {
  const std::vector<WindowEye> eyes = stereoEyes();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, noise_px);
  std::vector<WindowMeasurement> out;
  for (int f = 0; f < frames; ++f) {
    const Pose T_base_tool =
        geometry::makePose(Eigen::AngleAxisd(3.14159 * u(rng), randomUnit(rng)).toRotationMatrix(),
                           Vec3(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)));
    std::vector<Vec3> points = toolKeypoints();
    for (std::size_t e = 0; e < eyes.size(); ++e) {
      for (std::size_t k = 0; k < points.size() + 2; ++k) {
        const bool edge = k >= points.size();
        const Vec3 p_base =
            T_base_tool * (edge ? Vec3(0.002, 0.0, k % 2 == 0 ? -0.02 : -0.03) : points[k]);
        const auto uv =
            camera::projectFromFrame(eyes[e].camera, eyes[e].T_eye_cam * T_true, p_base);
        if (!uv) continue;
        KeypointMeasurement m{*uv + Vec2(n(rng), n(rng)), p_base};
        if (edge) {
          const double a = 3.14159 * u(rng);
          const Vec2 normal(std::cos(a), std::sin(a));
          m.normal = normal;
          m.uv = *uv + n(rng) * normal + 30.0 * u(rng) * Vec2(-normal.y(), normal.x());
        }
        if (u(rng) * 0.5 + 0.5 < outliers) {
          const double a = 3.14159 * u(rng);
          m.uv += (60.0 + 40.0 * u(rng)) * Vec2(std::cos(a), std::sin(a));
        }
        out.push_back({e, m});
      }
    }
  }
  return out;
}

// What the tracker gives it: an EKF estimate a few millimetres off (here up to 5 mm and 3
// degrees) and ten seconds of frames with a fifth of wrong matches. The solve lands at the noise
// level, and no higher in cost than the truth itself.
TEST(HandEyeWindow, SolvesTheHandEyeDespiteWrongMatches) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const HandEyeWindowOptions options;
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T_true = randomCorrection(rng, 15.0, 8.0) * calibrated();
    const Pose T_start = randomCorrection(rng, 5.0, 3.0) * T_true;
    const std::vector<WindowMeasurement> m = windowFrames(T_true, rng, 50, 0.5, 0.2);
    const auto solved = solveHandEyeWindow(eyes, m, T_start, options);
    ASSERT_TRUE(solved.has_value()) << "trial " << trial;
    EXPECT_EQ(solved->measurements, m.size());
    EXPECT_LT(solved->cost, solved->cost_start) << "trial " << trial;
    EXPECT_LE(solved->cost,
              handEyeWindowCost(eyes, m, T_true, options.loss_scale_px).cost * (1.0 + 1e-9))
        << "trial " << trial;
    const double e = worstErrorMm(solved->T_cam_base, T_true);
    EXPECT_LT(e, 0.2) << "trial " << trial << ": started " << worstErrorMm(T_start, T_true)
                      << " mm off";
    worst = std::max(worst, e);
  }
  std::printf(
      "window solve, 20 trials from up to 5 mm / 3 deg, 20 %% wrong matches: worst %.3f mm "
      "over the working volume\n",
      worst);
}

// The cost the solve reports is the cost function's, and it never rises: not from the truth,
// nor from a start so far off that the loss flattens.
TEST(HandEyeWindow, TheCostNeverRises) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const HandEyeWindowOptions options;
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T_true = randomCorrection(rng, 15.0, 8.0) * calibrated();
    const Pose T_start = trial % 2 == 0 ? T_true : randomCorrection(rng, 30.0, 15.0) * T_true;
    const std::vector<WindowMeasurement> m = windowFrames(T_true, rng, 10, 1.0, 0.3);
    const auto solved = solveHandEyeWindow(eyes, m, T_start, options);
    ASSERT_TRUE(solved.has_value());
    EXPECT_LE(solved->cost, solved->cost_start);
    EXPECT_NEAR(solved->cost_start, handEyeWindowCost(eyes, m, T_start, options.loss_scale_px).cost,
                1e-9);
    EXPECT_NEAR(solved->cost,
                handEyeWindowCost(eyes, m, solved->T_cam_base, options.loss_scale_px).cost, 1e-9);
  }
}

// An edge point is measured along its normal only: sliding it along the edge costs nothing,
// across it costs the Cauchy loss.
TEST(HandEyeWindow, AnEdgePointCountsAlongItsNormalOnly) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const Vec3 p_base(0.0, 0.0, 0.0);
  const Vec2 uv = *camera::projectFromFrame(testCamera(), calibrated(), p_base);
  const Vec2 normal = Vec2(1.0, 2.0).normalized();
  const Vec2 along(-normal.y(), normal.x());
  const auto cost = [&](const Vec2& at) {
    const std::vector<WindowMeasurement> m{{0, {at, p_base, normal}}};
    return handEyeWindowCost(eyes, m, calibrated(), 2.0).cost;
  };
  EXPECT_NEAR(cost(uv + 25.0 * along), 0.0, 1e-9);
  EXPECT_NEAR(cost(uv + 3.0 * normal), 4.0 * std::log1p(9.0 / 4.0), 1e-6);
  // A keypoint (no normal) counts in both directions.
  const std::vector<WindowMeasurement> point{{0, {uv + 3.0 * along, p_base}}};
  EXPECT_NEAR(handEyeWindowCost(eyes, point, calibrated(), 2.0).cost, 4.0 * std::log1p(9.0 / 4.0),
              1e-6);
}

// The residuals' robust scale: the noise's sigma for Gaussian residuals, nearly unchanged by a
// fifth of gross outliers, and growing with the pose's error.
TEST(HandEyeWindow, TheResidualScaleIsTheNoiseDespiteOutliers) {
  std::mt19937 rng(11);
  const std::vector<WindowEye> eyes = stereoEyes();
  const Pose T_true = randomCorrection(rng, 15.0, 8.0) * calibrated();
  for (const double noise : {1.0, 3.0, 7.0}) {
    const std::vector<WindowMeasurement> clean = windowFrames(T_true, rng, 20, noise, 0.0);
    const std::vector<WindowMeasurement> dirty = windowFrames(T_true, rng, 20, noise, 0.2);
    const auto a = handEyeWindowResidualScale(eyes, clean, T_true);
    const auto b = handEyeWindowResidualScale(eyes, dirty, T_true);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(*a, noise, 0.15 * noise) << noise;
    EXPECT_NEAR(*b, noise, 0.4 * noise) << noise;
  }
  const std::vector<WindowMeasurement> m = windowFrames(T_true, rng, 20, 1.0, 0.0);
  const Pose off = randomCorrection(rng, 3.0, 1.0) * T_true;
  EXPECT_GT(*handEyeWindowResidualScale(eyes, m, off),
            2.0 * *handEyeWindowResidualScale(eyes, m, T_true));
  EXPECT_FALSE(handEyeWindowResidualScale(eyes, {}, T_true).has_value());
}

TEST(HandEyeWindow, NothingInFrontOfTheEyesGivesNoSolution) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const Vec3 behind = calibrated().inverse() * Vec3(0.0, 0.0, -0.1);
  const std::vector<WindowMeasurement> m{{0, {Vec2(360.0, 288.0), behind}},
                                         {1, {Vec2(360.0, 288.0), behind}}};
  EXPECT_FALSE(solveHandEyeWindow(eyes, m, calibrated(), {}).has_value());
  EXPECT_FALSE(solveHandEyeWindow(eyes, {}, calibrated(), {}).has_value());
}

TEST(HandEyeWindow, BadInputIsNamed) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const std::vector<WindowMeasurement> m{{2, {Vec2(360.0, 288.0), Vec3::Zero()}}};
  EXPECT_NE(testing::errorOf([&] {
              (void)solveHandEyeWindow(eyes, m, calibrated(), {});
            }).find("eye 2 of a measurement, the rig has 2"),
            std::string::npos);
  const auto field = [](auto set) {
    HandEyeWindowOptions o;
    set(o);
    return testing::errorOf([&] { o.validate(); });
  };
  EXPECT_NE(field([](auto& o) { o.frame_interval_s = -1.0; }).find("frame_interval_s"),
            std::string::npos);
  EXPECT_NE(field([](auto& o) { o.max_frames = 0; }).find("max_frames"), std::string::npos);
  EXPECT_NE(field([](auto& o) { o.min_frames = 60; }).find("min_frames"), std::string::npos);
  EXPECT_NE(field([](auto& o) {
              o.loss_scale_px = std::numeric_limits<double>::quiet_NaN();
            }).find("loss_scale_px"),
            std::string::npos);
  EXPECT_NE(field([](auto& o) { o.iterations = 0; }).find("iterations"), std::string::npos);
  EXPECT_TRUE(field([](auto&) {}).empty());
  HandEyeWindowOptions bad;
  bad.iterations = 0;
  EXPECT_NE(testing::errorOf([&] { HandEyeWindow w(bad); }).find("HandEyeWindowOptions"),
            std::string::npos);
}

// A moving endoscope: frames stored before the camera moved (9 degrees, 6 mm) are kept, seen from
// where their camera now is. Just after the move (ten earlier frames, one new) the solve lands
// on the hand-eye in the new camera, and the residuals at it are the noise's; the same frames
// left where they were outweigh the new one and pull the solve back to the old camera's.
TEST(HandEyeWindow, FramesFromBeforeACameraMoveStayUsable) {
  const std::vector<WindowEye> eyes = stereoEyes();
  const HandEyeWindowOptions options;
  std::mt19937 rng(13);
  const Pose T_old_base = randomCorrection(rng, 15.0, 8.0) * calibrated();
  const Pose T_new_old = geometry::makePose(
      Eigen::AngleAxisd(9.0 * 3.14159 / 180.0, Vec3(0.3, 1.0, 0.1).normalized()).toRotationMatrix(),
      Vec3(0.002, -0.003, 0.0047));
  const Pose T_new_base = T_new_old * T_old_base;
  HandEyeWindow window(options);
  HandEyeWindow stale(options);
  const auto at = [](int f) { return static_cast<std::int64_t>(f) * 200'000'000; };
  for (int f = 0; f < 10; ++f) {
    const std::vector<WindowMeasurement> frame = windowFrames(T_old_base, rng, 1, 0.5, 0.1);
    ASSERT_TRUE(window.addFrame(at(f), frame));
    ASSERT_TRUE(stale.addFrame(at(f), frame));
  }
  window.moveCamera(T_new_old);
  for (int f = 10; f < 11; ++f) {
    const std::vector<WindowMeasurement> frame = windowFrames(T_new_base, rng, 1, 0.5, 0.1);
    ASSERT_TRUE(window.addFrame(at(f), frame));
    ASSERT_TRUE(stale.addFrame(at(f), frame));
  }
  const WindowProblem moved = window.problem(eyes);
  EXPECT_EQ(moved.eyes.size(), 2U + 10U * 2U);  // the rig's, then each earlier frame's own
  EXPECT_EQ(moved.measurements.size(), window.measurements().size());
  const Pose T_start = randomCorrection(rng, 3.0, 2.0) * T_new_base;
  const auto solved = solveHandEyeWindow(moved.eyes, moved.measurements, T_start, options);
  ASSERT_TRUE(solved.has_value());
  const double moved_error = worstErrorMm(solved->T_cam_base, T_new_base);
  EXPECT_LT(moved_error, 0.2);
  EXPECT_LT(*handEyeWindowResidualScale(moved.eyes, moved.measurements, solved->T_cam_base), 1.0);
  const WindowProblem left = stale.problem(eyes);
  EXPECT_EQ(left.eyes.size(), 2U);  // never moved: the rig's eyes only
  const auto wrong = solveHandEyeWindow(left.eyes, left.measurements, T_start, options);
  ASSERT_TRUE(wrong.has_value());
  const double stale_error = worstErrorMm(wrong->T_cam_base, T_new_base);
  EXPECT_GT(stale_error, 5.0);
  std::printf(
      "window solve after a 9 deg / 6 mm camera move: %.3f mm with the frames moved, "
      "%.1f mm with them left in the old camera\n",
      moved_error, stale_error);

  EXPECT_NE(testing::errorOf([&] {
              Pose nan = Pose::Identity();
              nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
              window.moveCamera(nan);
            }).find("not finite"),
            std::string::npos);
  EXPECT_NE(testing::errorOf([&] {
              (void)window.problem(std::span<const WindowEye>(eyes).first(1));
            }).find("eye 1 of a measurement, the rig has 1"),
            std::string::npos);
}

// One frame per interval, the oldest dropped past max_frames, non-finite measurements dropped, an
// empty frame not stored, and an earlier stamp restarts the window.
TEST(HandEyeWindow, StoresOneFramePerInterval) {
  HandEyeWindowOptions options;
  options.frame_interval_s = 0.2;
  options.max_frames = 5;
  options.min_frames = 3;
  HandEyeWindow window(options);
  const auto frame = [](double u) {
    return std::vector<WindowMeasurement>{{0, {Vec2(u, 1.0), Vec3(0.0, 0.0, 0.1)}},
                                          {1, {Vec2(u, 2.0), Vec3(0.0, 0.0, 0.1)}}};
  };
  const auto at = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); };
  EXPECT_TRUE(window.addFrame(at(0.0), frame(0.0)));
  EXPECT_FALSE(window.addFrame(at(0.1), frame(0.1)));  // within the interval
  EXPECT_TRUE(window.addFrame(at(0.2), frame(0.2)));
  EXPECT_FALSE(window.ready());
  EXPECT_TRUE(window.addFrame(at(0.4), frame(0.4)));
  EXPECT_TRUE(window.ready());
  for (int i = 3; i < 8; ++i)
    EXPECT_TRUE(window.addFrame(at(0.2 * i), frame(0.2 * i)));
  EXPECT_EQ(window.frameCount(), 5U);
  const std::vector<WindowMeasurement> stored = window.measurements();
  ASSERT_EQ(stored.size(), 10U);
  EXPECT_NEAR(stored.front().keypoint.uv.x(), 0.6, 1e-12);  // frames 0-2 dropped
  EXPECT_EQ(stored[1].eye, 1U);
  EXPECT_NEAR(stored.back().keypoint.uv.x(), 1.4, 1e-12);

  std::vector<WindowMeasurement> bad = frame(2.0);
  bad[0].keypoint.uv.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(window.addFrame(at(2.0), bad));
  EXPECT_EQ(window.measurements().size(), 9U);
  bad[1].keypoint.p_base.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(window.addFrame(at(3.0), bad));  // nothing finite left
  EXPECT_FALSE(window.addFrame(at(4.0), {}));

  EXPECT_TRUE(window.addFrame(at(1.0), frame(1.0)));  // earlier: a new start
  EXPECT_EQ(window.frameCount(), 1U);
  window.reset();
  EXPECT_EQ(window.frameCount(), 0U);
}

}  // namespace
}  // namespace sarpd::tracking

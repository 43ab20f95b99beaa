// PnP (re)initialisation on synthetic keypoints of a tool-sized object over several frames, with
// noise and gross outliers; the accumulator; the re-initialisation check.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/pnp_initializer.hpp>

#include "tracking_test_util.hpp"

namespace sarpd::tracking {
namespace {

using test::calibrated;
using test::randomCorrection;
using test::randomUnit;
using test::testCamera;
using test::toolKeypoints;
using test::worstErrorMm;

constexpr double kDeg = 3.14159265358979 / 180.0;

/// `frames` frames of the tool at random configurations within 3 cm of the base origin (the camera
/// sees it at 10 to 20 cm), projected through T_true with Gaussian pixel noise. Every keypoint
/// is in the image.
std::vector<KeypointMeasurement> frames(const Pose& T_true, std::mt19937& rng, int frames,
                                        double noise_px) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, noise_px);
  std::vector<KeypointMeasurement> out;
  for (int f = 0; f < frames;) {
    const Pose T_base_tool =
        geometry::makePose(Eigen::AngleAxisd(3.14159 * u(rng), randomUnit(rng)).toRotationMatrix(),
                           Vec3(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)));
    std::vector<KeypointMeasurement> frame;
    for (const Vec3& k : toolKeypoints()) {
      const Vec3 p_base = T_base_tool * k;
      const Vec3 p_cam = T_true * p_base;
      const auto uv = camera::project(testCamera(), p_cam);
      if (!uv || p_cam.z() < 0.10 || p_cam.z() > 0.20 || uv->x() < 0 || uv->y() < 0 ||
          uv->x() > 719 || uv->y() > 575)
        break;
      frame.push_back({*uv + Vec2(n(rng), n(rng)), p_base});
    }
    if (frame.size() != toolKeypoints().size()) continue;
    out.insert(out.end(), frame.begin(), frame.end());
    ++f;
  }
  return out;
}

/// The q-quantile of v (sorted in place).
double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

struct PnpTrialStats {
  std::vector<double> translation_mm;  ///< |t - t_true|: the base origin in the camera frame
  std::vector<double> rotation_deg;
  std::vector<double> keypoint_mm;  ///< worst 3D error over the trial's keypoints
};

/// `trials` random trials: the true hand-eye 8 mm / 4 deg off the calibration (the prior),
/// `frame_count` frames of six keypoints with 0.5 px noise, and 22 % of them (rounded) replaced
/// by gross outliers 20 to 100 px off. Checks each trial: ok, exactly the outliers rejected, RMS
/// at the noise level, and the refinement at the least-squares optimum (its reprojection cost
/// no higher than the truth's).
PnpTrialStats pnpTrials(int trials, int frame_count, std::uint32_t seed) {
  const PnpOptions options;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PnpTrialStats s;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose T_true = randomCorrection(rng, 8.0, 4.0) * calibrated();
    std::vector<KeypointMeasurement> k = frames(T_true, rng, frame_count, 0.5);
    std::vector<bool> outlier(k.size(), false);
    const auto n_out = static_cast<int>(std::lround(0.22 * static_cast<double>(k.size())));
    for (int m = 0; m < n_out;) {
      const auto i = std::uniform_int_distribution<std::size_t>(0, k.size() - 1)(rng);
      if (outlier[i]) continue;
      outlier[i] = true;
      const double a = 3.14159 * u(rng);
      k[i].uv += (60.0 + 40.0 * u(rng)) * Vec2(std::cos(a), std::sin(a));
      ++m;
    }
    const PnpResult r = estimateHandEyePnp(testCamera(), k, calibrated(), options);
    EXPECT_TRUE(r.ok()) << "trial " << trial << ": " << r.reason;
    if (!r.ok()) continue;
    EXPECT_TRUE(r.reason.empty());
    EXPECT_EQ(r.inliers, k.size() - static_cast<std::size_t>(n_out)) << "trial " << trial;
    double cost = 0.0;
    double cost_true = 0.0;
    double worst = 0.0;
    for (std::size_t i = 0; i < k.size(); ++i) {
      EXPECT_EQ(r.inlier_mask[i], !outlier[i]) << "trial " << trial << " i " << i;
      worst = std::max(worst, 1e3 * (r.T_cam_base * k[i].p_base - T_true * k[i].p_base).norm());
      if (outlier[i]) continue;
      cost += (k[i].uv - *camera::projectFromFrame(testCamera(), r.T_cam_base, k[i].p_base))
                  .squaredNorm();
      cost_true +=
          (k[i].uv - *camera::projectFromFrame(testCamera(), T_true, k[i].p_base)).squaredNorm();
    }
    EXPECT_LE(cost, cost_true * (1.0 + 1e-9)) << "trial " << trial;
    EXPECT_LT(r.rms_reprojection_px, 0.8) << "trial " << trial;
    const geometry::PoseDistance e = geometry::poseDistance(r.T_cam_base, T_true);
    s.translation_mm.push_back(1e3 * e.translation);
    s.rotation_deg.push_back(e.rotation / kDeg);
    s.keypoint_mm.push_back(worst);
  }
  std::printf(
      "PnP, %d frames, %d trials: translation median %.3f / p90 %.3f / max %.3f mm; "
      "rotation median %.3f / p90 %.3f / max %.3f deg; worst keypoint median %.3f / max "
      "%.3f mm\n",
      frame_count, trials, quantile(s.translation_mm, 0.5), quantile(s.translation_mm, 0.9),
      quantile(s.translation_mm, 1.0), quantile(s.rotation_deg, 0.5), quantile(s.rotation_deg, 0.9),
      quantile(s.rotation_deg, 1.0), quantile(s.keypoint_mm, 0.5), quantile(s.keypoint_mm, 1.0));
  return s;
}

// Three frames of six keypoints, 4 of 18 gross outliers. The estimate is at the least-squares
// optimum in every trial, so what is left is the noise: with a tool-sized object the rotation is
// the weak part (measured over 100 trials: translation median 0.16 mm, rotation median 0.18
// deg, worst 0.7 deg).
TEST(PnpInitializer, FindsThePoseThroughNoiseAndOutliers) {
  PnpTrialStats s = pnpTrials(100, 3, 11);
  ASSERT_EQ(s.translation_mm.size(), 100U);
  EXPECT_LT(quantile(s.translation_mm, 0.5), 0.25);
  EXPECT_LT(quantile(s.translation_mm, 0.9), 0.6);
  EXPECT_LT(quantile(s.rotation_deg, 0.5), 0.25);
  EXPECT_LT(quantile(s.rotation_deg, 0.9), 0.45);
  EXPECT_LT(quantile(s.keypoint_mm, 0.5), 0.35);
  EXPECT_LT(quantile(s.keypoint_mm, 1.0), 1.6);
}

// Ten frames (the accumulator's default maximum), 13 of 60 gross outliers: within 0.35 mm and
// 0.3 deg in every trial (measured over 50: 0.21 mm, 0.19 deg).
TEST(PnpInitializer, MoreFramesGiveATighterPose) {
  PnpTrialStats s = pnpTrials(50, 10, 12);
  ASSERT_EQ(s.translation_mm.size(), 50U);
  EXPECT_LT(quantile(s.translation_mm, 1.0), 0.35);
  EXPECT_LT(quantile(s.rotation_deg, 1.0), 0.3);
  EXPECT_LT(quantile(s.keypoint_mm, 1.0), 0.5);
}

// Without noise the estimate is exact (the refinement works in distorted pixels).
TEST(PnpInitializer, ExactWithoutNoise) {
  std::mt19937 rng(3);
  const Pose T_true = randomCorrection(rng, 8.0, 4.0) * calibrated();
  const PnpResult r =
      estimateHandEyePnp(testCamera(), frames(T_true, rng, 3, 0.0), calibrated(), PnpOptions{});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(worstErrorMm(r.T_cam_base, T_true), 1e-6);
  EXPECT_LT(r.rms_reprojection_px, 1e-6);
}

TEST(PnpInitializer, TooFewPointsGiveAReason) {
  std::mt19937 rng(4);
  std::vector<KeypointMeasurement> k = frames(calibrated(), rng, 1, 0.5);
  k.resize(5);
  const PnpResult r = estimateHandEyePnp(testCamera(), k, calibrated(), PnpOptions{});
  EXPECT_EQ(r.status, PnpStatus::kTooFewPoints);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("5 usable"), std::string::npos) << r.reason;
  EXPECT_EQ(r.inlier_mask, std::vector<bool>(5, false));
  EXPECT_EQ(r.T_cam_base.matrix(), calibrated().matrix());
  // Non-finite measurements do not count.
  std::vector<KeypointMeasurement> bad = frames(calibrated(), rng, 1, 0.5);
  bad[0].uv.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(estimateHandEyePnp(testCamera(), bad, calibrated(), PnpOptions{}).status,
            PnpStatus::kTooFewPoints);
  EXPECT_EQ(estimateHandEyePnp(testCamera(), {}, calibrated(), PnpOptions{}).status,
            PnpStatus::kTooFewPoints);
}

TEST(PnpInitializer, CollinearPointsAreDegenerate) {
  std::vector<KeypointMeasurement> k;
  for (int i = 0; i < 10; ++i) {
    const Vec3 p = Vec3(-0.02, 0.01, 0.0) + 0.004 * i * Vec3(1.0, 0.5, 0.3);
    k.push_back({*camera::projectFromFrame(testCamera(), calibrated(), p), p});
  }
  const PnpResult r = estimateHandEyePnp(testCamera(), k, calibrated(), PnpOptions{});
  EXPECT_EQ(r.status, PnpStatus::kDegenerate);
  EXPECT_NE(r.reason.find("collinear"), std::string::npos) << r.reason;
  // All at one point.
  std::vector<KeypointMeasurement> same(8, k[0]);
  EXPECT_EQ(estimateHandEyePnp(testCamera(), same, calibrated(), PnpOptions{}).status,
            PnpStatus::kDegenerate);
}

// Pixels that fit no pose: RANSAC finds too few inliers.
TEST(PnpInitializer, RandomPixelsFailRansac) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 719.0);
  std::uniform_real_distribution<double> uy(0.0, 575.0);
  std::vector<KeypointMeasurement> k = frames(calibrated(), rng, 3, 0.0);
  for (KeypointMeasurement& m : k)
    m.uv = Vec2(ux(rng), uy(rng));
  const PnpResult r = estimateHandEyePnp(testCamera(), k, calibrated(), PnpOptions{});
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.status == PnpStatus::kRansacFailed || r.status == PnpStatus::kFarFromPrior)
      << pnpStatusName(r.status) << ": " << r.reason;
  EXPECT_FALSE(r.reason.empty());
}

// A good fit far from the calibration is refused: translation, then rotation.
TEST(PnpInitializer, FarFromThePriorIsRefused) {
  std::mt19937 rng(6);
  const Pose shifted =
      geometry::makePose(calibrated().linear(), calibrated().translation() + Vec3(0.035, 0.0, 0.0));
  const PnpResult r =
      estimateHandEyePnp(testCamera(), frames(shifted, rng, 3, 0.5), calibrated(), PnpOptions{});
  EXPECT_EQ(r.status, PnpStatus::kFarFromPrior) << r.reason;
  EXPECT_NE(r.reason.find("mm"), std::string::npos);
  const Pose turned = geometry::makePose(
      Eigen::AngleAxisd(25.0 * kDeg, Vec3::UnitZ()).toRotationMatrix() * calibrated().linear(),
      calibrated().translation());
  EXPECT_EQ(
      estimateHandEyePnp(testCamera(), frames(turned, rng, 3, 0.5), calibrated(), PnpOptions{})
          .status,
      PnpStatus::kFarFromPrior);
  // With a looser bound the same data is accepted.
  PnpOptions loose;
  loose.max_rotation_from_prior_rad = 0.6;
  const PnpResult ok =
      estimateHandEyePnp(testCamera(), frames(turned, rng, 3, 0.5), calibrated(), loose);
  ASSERT_TRUE(ok.ok()) << ok.reason;
  EXPECT_LT(worstErrorMm(ok.T_cam_base, turned), 0.6);
}

TEST(PnpInitializer, AccumulatesFramesUntilReady) {
  std::mt19937 rng(8);
  const Pose T_true = randomCorrection(rng, 5.0, 2.0) * calibrated();
  PnpInitializer init;  // 12 points, 3 frames, 5 mm spread, 10 frames kept
  EXPECT_FALSE(init.ready());
  EXPECT_EQ(init.estimate(testCamera(), calibrated(), PnpOptions{}).status, PnpStatus::kNotReady);
  for (int f = 0; f < 2; ++f)
    init.addFrame(frames(T_true, rng, 1, 0.5));
  EXPECT_EQ(init.frameCount(), 2U);
  EXPECT_EQ(init.pointCount(), 12U);
  EXPECT_FALSE(init.ready());  // two frames only
  // An empty or all-NaN frame is not a frame.
  init.addFrame({});
  KeypointMeasurement nan{Vec2(std::nan(""), 1.0), Vec3::Zero()};
  init.addFrame(std::vector<KeypointMeasurement>{nan});
  EXPECT_EQ(init.frameCount(), 2U);
  init.addFrame(frames(T_true, rng, 1, 0.5));
  EXPECT_TRUE(init.ready());
  const PnpResult r = init.estimate(testCamera(), calibrated(), PnpOptions{});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(worstErrorMm(r.T_cam_base, T_true), 1.0);
  // The oldest frames go beyond max_frames.
  for (int f = 0; f < 12; ++f)
    init.addFrame(frames(T_true, rng, 1, 0.5));
  EXPECT_EQ(init.frameCount(), 10U);
  EXPECT_EQ(init.measurements().size(), 60U);
  init.reset();
  EXPECT_EQ(init.frameCount(), 0U);
  EXPECT_FALSE(init.ready());
}

// Frames that all see the same points (the tool not moving, all on a line) never get ready.
TEST(PnpInitializer, NotReadyWithoutSpread) {
  std::vector<KeypointMeasurement> line;
  for (int i = 0; i < 6; ++i) {
    const Vec3 p = 0.005 * i * Vec3(1.0, 0.0, 0.0);
    line.push_back({*camera::projectFromFrame(testCamera(), calibrated(), p), p});
  }
  PnpInitializer init;
  for (int f = 0; f < 5; ++f)
    init.addFrame(line);
  EXPECT_EQ(init.pointCount(), 30U);
  EXPECT_FALSE(init.ready());
  EXPECT_NE(init.estimate(testCamera(), calibrated(), PnpOptions{}).reason.find("spread"),
            std::string::npos);
}

// Each threshold axis triggers alone, just above its threshold, and not just below.
TEST(NeedsReinit, TriggersOnEachAxis) {
  const HandEyeReinitOptions o;  // 10 mm, 0.087 rad
  const Pose calib = calibrated();
  const auto moved = [&](const Vec3& dt, const geometry::Rpy& rpy) {
    return geometry::makePose(geometry::rotationFromRpy(rpy) * calib.linear(),
                              calib.translation() + dt);
  };
  EXPECT_FALSE(needsReinit(calib, calib, o));
  EXPECT_FALSE(needsReinit(moved(Vec3(0.0, 0.0095, 0.0), {}), calib, o));
  EXPECT_TRUE(needsReinit(moved(Vec3(0.0, 0.0105, 0.0), {}), calib, o));
  EXPECT_TRUE(needsReinit(moved(Vec3(0.006, 0.006, 0.006), {}), calib, o));  // 10.4 mm
  const double below = 0.085;
  const double above = 0.089;
  EXPECT_FALSE(needsReinit(moved(Vec3::Zero(), {below, 0.0, 0.0}), calib, o));
  EXPECT_TRUE(needsReinit(moved(Vec3::Zero(), {above, 0.0, 0.0}), calib, o));
  EXPECT_FALSE(needsReinit(moved(Vec3::Zero(), {0.0, -below, 0.0}), calib, o));
  EXPECT_TRUE(needsReinit(moved(Vec3::Zero(), {0.0, -above, 0.0}), calib, o));
  EXPECT_FALSE(needsReinit(moved(Vec3::Zero(), {0.0, 0.0, below}), calib, o));
  EXPECT_TRUE(needsReinit(moved(Vec3::Zero(), {0.0, 0.0, above}), calib, o));
  // Everything just below at once is still no re-initialisation (each axis on its own).
  EXPECT_FALSE(needsReinit(moved(Vec3(0.0, 0.0, 0.0095), {below, below, -below}), calib, o));
  const HandEyeDrift d = handEyeDrift(moved(Vec3(0.0, 0.003, 0.004), {0.01, 0.02, 0.03}), calib);
  EXPECT_NEAR(d.translation_m, 0.005, 1e-12);
  EXPECT_NEAR(d.rpy.roll, 0.01, 1e-12);
  EXPECT_NEAR(d.rpy.pitch, 0.02, 1e-12);
  EXPECT_NEAR(d.rpy.yaw, 0.03, 1e-12);
  Pose broken = calib;
  broken.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(needsReinit(broken, calib, o));
}

TEST(PnpOptions, ValidateNamesTheField) {
  PnpOptions o;
  o.ransac_threshold_px = -1.0;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("ransac_threshold_px"), std::string::npos);
  o = PnpOptions{};
  o.min_points = 3;
  EXPECT_NE(testing::errorOf([&] {
              (void)estimateHandEyePnp(testCamera(), {}, calibrated(), o);
            }).find("min_points"),
            std::string::npos);
  o = PnpOptions{};
  o.ransac_confidence = 1.0;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("ransac_confidence"), std::string::npos);
  PnpInitializerOptions i;
  i.max_frames = 1;
  EXPECT_NE(testing::errorOf([&] { PnpInitializer bad(i); }).find("max_frames"), std::string::npos);
  HandEyeReinitOptions r;
  r.max_angle_rad = 0.0;
  EXPECT_NE(testing::errorOf([&] {
              (void)needsReinit(calibrated(), calibrated(), r);
            }).find("max_angle_rad"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::tracking

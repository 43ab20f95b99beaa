// The hand-eye EKF on synthetic keypoints: it finds a known correction, gates outliers, and keeps
// its covariance symmetric and positive definite.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>

#include "tracking_test_util.hpp"

namespace sarpd::tracking {
namespace {

using test::calibrated;
using test::randomUnit;
using test::testCamera;
using test::toolKeypoints;

/// Keypoints spread over a tool-sized volume around the base origin, seen through the TRUE pose.
std::vector<KeypointMeasurement> keypoints(const Pose& T_true, std::mt19937& rng,
                                           double pixel_noise) {
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  std::normal_distribution<double> n(0.0, pixel_noise);
  std::vector<KeypointMeasurement> out;
  for (int i = 0; i < 12; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const auto uv = camera::project(testCamera(), T_true * p);
    if (!uv) continue;
    out.push_back({*uv + Vec2(n(rng), n(rng)), p});
  }
  return out;
}

bool positiveDefinite(const Mat6& P) {
  return (P - P.transpose()).norm() < 1e-12 * P.norm() &&
         Eigen::SelfAdjointEigenSolver<Mat6>(P).eigenvalues().minCoeff() > 0.0;
}

// A known camera motion moves the estimate, and the covariance so that any perturbation of the
// old estimate, carried by the motion, is as likely under the new covariance as it was under the
// old one (the Mahalanobis distance is kept).
TEST(HandEyeEkf, AKnownCameraMotionMovesTheEstimateAndItsCovariance) {
  std::mt19937 rng(31);
  HandEyeEkfState state;
  state.T_cam_base = test::randomCorrection(rng, 5.0, 3.0) * calibrated();
  Mat6 L = Mat6::Random();
  state.P = 1e-4 * (L * L.transpose() + Mat6::Identity());
  const Mat6 P_old = state.P;
  const Pose T_old = state.T_cam_base;
  const Pose T_camnew_camold = test::randomCorrection(rng, 20.0, 15.0);
  moveHandEyeCamera(state, T_camnew_camold);
  EXPECT_TRUE(state.T_cam_base.isApprox(T_camnew_camold * T_old, 1e-12));
  EXPECT_TRUE(positiveDefinite(state.P));
  for (int i = 0; i < 20; ++i) {
    Vec6 delta;
    delta << 0.005 * randomUnit(rng), 0.02 * randomUnit(rng);
    const Pose perturbed = T_camnew_camold * geometry::se3Exp(delta) * T_old;
    const Vec6 delta_new = geometry::se3Log(perturbed * state.T_cam_base.inverse());
    EXPECT_NEAR(delta_new.dot(state.P.inverse() * delta_new), delta.dot(P_old.inverse() * delta),
                1e-6 * delta.dot(P_old.inverse() * delta));
  }
}

// With the calibration 8 mm / 4 degrees off, a few frames of keypoints bring the estimate to the
// true hand-eye within a fraction of a millimetre, for many random errors.
TEST(HandEyeEkf, FindsAKnownCorrection) {
  const HandEyeEkfOptions options;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vec6 x_true;
    const Vec3 t = Vec3(u(rng), u(rng), u(rng)).normalized() * 0.008;
    const Vec3 w = Vec3(u(rng), u(rng), u(rng)).normalized() * (4.0 * 3.14159265 / 180.0);
    x_true << t, w;
    const Pose T_true = geometry::se3Exp(x_true) * calibrated();
    HandEyeEkfState s = initialHandEyeState(calibrated(), options);
    HandEyeUpdateReport last;
    for (int frame = 0; frame < 30; ++frame) {
      predictHandEye(s, 1.0 / 30.0, options);
      last = updateHandEye(s, testCamera(), keypoints(T_true, rng, 0.5), options);
      ASSERT_TRUE(positiveDefinite(s.P)) << "trial " << trial << " frame " << frame;
    }
    EXPECT_GT(last.used, 8U);
    const Vec6 e = geometry::se3Log(s.T_cam_base * T_true.inverse());
    // Errors measured at the keypoints, which is what the overlay shows.
    double worst_mm = 0.0;
    for (const Vec3& p : {Vec3(0.02, 0, 0), Vec3(0, 0.02, 0), Vec3(0, 0, 0.02), Vec3(0, 0, 0)})
      worst_mm = std::max(worst_mm, 1e3 * (s.T_cam_base * p - T_true * p).norm());
    EXPECT_LT(worst_mm, 0.5) << "trial " << trial << " e = " << e.transpose();
    EXPECT_LT(last.rms_residual_px, 1.5);
    EXPECT_NEAR((correctionOf(s, calibrated()) - x_true).norm(), 0.0, 0.01);
  }
}

// Keypoints seen by the right eye only (T_right_left a 5 mm baseline and a small turn) bring the
// LEFT camera's hand-eye to the truth: the adjoint carries the eye's Jacobian to the state. With
// the extrinsic left out (the right eye's pixels taken as the left's) it does not.
TEST(HandEyeEkf, RightEyeMeasurementsCorrectTheLeftHandEye) {
  const HandEyeEkfOptions options;
  std::mt19937 rng(5);
  Pose T_right_left = Pose::Identity();
  T_right_left.linear() =
      Eigen::AngleAxisd(0.03, Vec3(1.0, 0.1, 0.0).normalized()).toRotationMatrix();
  T_right_left.translation() = Vec3(-0.005, 0.0002, 0.0);
  Vec6 x_true;
  x_true << 0.005, -0.004, 0.003, 0.03, -0.04, 0.05;
  const Pose T_true = geometry::se3Exp(x_true) * calibrated();
  HandEyeEkfState s = initialHandEyeState(calibrated(), options);
  HandEyeEkfState wrong = s;
  for (int frame = 0; frame < 30; ++frame) {
    predictHandEye(s, 1.0 / 30.0, options);
    predictHandEye(wrong, 1.0 / 30.0, options);
    const std::vector<KeypointMeasurement> k = keypoints(T_right_left * T_true, rng, 0.5);
    (void)updateHandEye(s, testCamera(), T_right_left, k, options);
    (void)updateHandEye(wrong, testCamera(), k, options);
  }
  double worst_mm = 0.0;
  double worst_wrong_mm = 0.0;
  for (const Vec3& p : {Vec3(0.02, 0, 0), Vec3(0, 0.02, 0), Vec3(0, 0, 0.02), Vec3(0, 0, 0)}) {
    worst_mm = std::max(worst_mm, 1e3 * (s.T_cam_base * p - T_true * p).norm());
    worst_wrong_mm = std::max(worst_wrong_mm, 1e3 * (wrong.T_cam_base * p - T_true * p).norm());
  }
  EXPECT_LT(worst_mm, 0.5);
  EXPECT_GT(worst_wrong_mm, 3.0);
  EXPECT_TRUE(positiveDefinite(s.P));
}

// Edge points (one scalar each, along their normal) carry the same information as keypoints
// once their normals vary: from the same 8 mm / 4 deg errors they converge as well. A point found
// far off along its normal is gated; one off along its edge (perpendicular to the normal) is not
// even seen as a residual.
TEST(HandEyeEkf, EdgePointsMeasureAlongTheirNormalOnly) {
  const HandEyeEkfOptions options;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  Vec6 x_true;
  x_true << 0.004, 0.006, -0.004, -0.05, 0.03, 0.04;
  const Pose T_true = geometry::se3Exp(x_true) * calibrated();
  HandEyeEkfState s = initialHandEyeState(calibrated(), options);
  for (int frame = 0; frame < 30; ++frame) {
    predictHandEye(s, 1.0 / 30.0, options);
    std::vector<KeypointMeasurement> edges = keypoints(T_true, rng, 0.5);
    for (KeypointMeasurement& k : edges) {
      const double a = angle(rng);
      k.normal = Vec2(std::cos(a), std::sin(a));
    }
    const HandEyeUpdateReport r = updateHandEye(s, testCamera(), edges, options);
    EXPECT_EQ(r.used + r.gated + r.not_in_view, edges.size());
  }
  double worst_mm = 0.0;
  for (const Vec3& p : {Vec3(0.02, 0, 0), Vec3(0, 0.02, 0), Vec3(0, 0, 0.02), Vec3(0, 0, 0)})
    worst_mm = std::max(worst_mm, 1e3 * (s.T_cam_base * p - T_true * p).norm());
  EXPECT_LT(worst_mm, 0.7);
  EXPECT_TRUE(positiveDefinite(s.P));

  // Settled at the truth: 30 px off along the edge changes nothing; 30 px along the normal is
  // gated.
  HandEyeEkfState settled = s;
  settled.T_cam_base = T_true;
  const Vec3 p(0.01, 0.0, 0.0);
  const Vec2 uv = *camera::project(testCamera(), T_true * p);
  const Vec2 n(0.6, 0.8);
  const Vec2 along(-0.8, 0.6);
  const std::vector<KeypointMeasurement> slid{{uv + 30.0 * along, p, n}};
  HandEyeEkfState a = settled;
  const HandEyeUpdateReport ra = updateHandEye(a, testCamera(), slid, options);
  EXPECT_EQ(ra.used, 1U);
  EXPECT_LT(ra.rms_residual_px, 1e-9);
  EXPECT_TRUE(a.T_cam_base.isApprox(T_true, 1e-12));
  const std::vector<KeypointMeasurement> off{{uv + 30.0 * n, p, n}};
  HandEyeEkfState b = settled;
  const HandEyeUpdateReport rb = updateHandEye(b, testCamera(), off, options);
  EXPECT_EQ(rb.gated, 1U);
  EXPECT_TRUE(b.T_cam_base.isApprox(T_true, 1e-12));
}

// A keypoint matched 40 px off (a wrong template match) is rejected; the others are used.
TEST(HandEyeEkf, GatesAnOutlier) {
  const HandEyeEkfOptions options;
  std::mt19937 rng(2);
  HandEyeEkfState s = initialHandEyeState(calibrated(), options);
  // Settle first, so that the covariance is small.
  for (int frame = 0; frame < 20; ++frame)
    (void)updateHandEye(s, testCamera(), keypoints(calibrated(), rng, 0.5), options);
  std::vector<KeypointMeasurement> k = keypoints(calibrated(), rng, 0.5);
  ASSERT_GE(k.size(), 4U);
  k[0].uv += Vec2(40.0, -25.0);
  const Pose before = s.T_cam_base;
  const HandEyeUpdateReport r = updateHandEye(s, testCamera(), k, options);
  EXPECT_EQ(r.gated, 1U);
  EXPECT_EQ(r.used, k.size() - 1);
  EXPECT_LT((s.T_cam_base.translation() - before.translation()).norm(), 2e-4);
  // Without the gate the outlier pulls the estimate away.
  HandEyeEkfOptions open = options;
  open.gate_chi2 = 1e12;
  HandEyeEkfState t = s;
  t.T_cam_base = before;
  (void)updateHandEye(t, testCamera(), k, open);
  EXPECT_GT((t.T_cam_base.translation() - before.translation()).norm(),
            (s.T_cam_base.translation() - before.translation()).norm());
}

TEST(HandEyeEkf, PredictGrowsTheCovarianceLinearly) {
  const HandEyeEkfOptions options;
  HandEyeEkfState s = initialHandEyeState(calibrated(), options);
  const Mat6 P0 = s.P;
  predictHandEye(s, 2.0, options);
  EXPECT_NEAR(s.P(0, 0) - P0(0, 0), 2.0 * 0.002 * 0.002, 1e-15);
  EXPECT_NEAR(s.P(5, 5) - P0(5, 5), 2.0 * 0.01 * 0.01, 1e-15);
  EXPECT_EQ(s.T_cam_base.matrix(), calibrated().matrix());  // a random walk keeps the mean
  EXPECT_THROW(predictHandEye(s, -1.0, options), Error);
  EXPECT_THROW(predictHandEye(s, std::nan(""), options), Error);
}

// Bad input is counted, never used; nothing used leaves the state as it was.
TEST(HandEyeEkf, BadKeypointsAreCountedNotUsed) {
  const HandEyeEkfOptions options;
  HandEyeEkfState s = initialHandEyeState(calibrated(), options);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<KeypointMeasurement> bad{
      {Vec2(nan, 10.0), Vec3(0, 0, 0)},
      {Vec2(100.0, 100.0), Vec3(0.0, 0.0, -0.5)},  // behind the camera through this hand-eye
  };
  const HandEyeUpdateReport r = updateHandEye(s, testCamera(), bad, options);
  EXPECT_EQ(r.used, 0U);
  EXPECT_EQ(r.gated, 1U);
  EXPECT_EQ(r.not_in_view, 1U);
  EXPECT_EQ(s.T_cam_base.matrix(), calibrated().matrix());
  EXPECT_EQ(s.P, initialHandEyeState(calibrated(), options).P);
}

TEST(HandEyeEkfOptions, ValidateNamesTheField) {
  HandEyeEkfOptions o;
  o.sigma_pixel = 0.0;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("sigma_pixel"), std::string::npos);
  o = HandEyeEkfOptions{};
  o.gate_chi2 = std::nan("");
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("gate_chi2"), std::string::npos);
}

}  // namespace
}  // namespace sarpd::tracking

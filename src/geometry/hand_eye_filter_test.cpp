#include <limits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/hand_eye_filter.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/se3.hpp>

#include "test_util.hpp"

namespace sarpd::geometry {
namespace {

Pose poseAt(double angle_z, const Vec3& p) {
  return makePose(Eigen::AngleAxisd(angle_z, Vec3::UnitZ()).toRotationMatrix(), p);
}

TEST(HandEyeFilter, DefaultsToPaperValue) {
  EXPECT_EQ(HandEyeFilterOptions{}.a, 0.8);
}

TEST(HandEyeFilter, ValidateNamesTheField) {
  for (const double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      HandEyeFilter f(HandEyeFilterOptions{bad});
      FAIL() << "accepted a = " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("HandEyeFilterOptions.a"), std::string::npos);
    }
  }
}

TEST(HandEyeFilter, NoEstimateBeforeFirstMeasurement) {
  HandEyeFilter f;
  EXPECT_FALSE(f.estimate().has_value());
  EXPECT_EQ(f.update(poseAt(0.3, Vec3(1, 2, 3))), HandEyeFilterUpdate::kInitialised);
  ASSERT_TRUE(f.estimate().has_value());
  EXPECT_TRUE(f.estimate()->isApprox(poseAt(0.3, Vec3(1, 2, 3)), 1e-12));
}

TEST(HandEyeFilter, AOneReturnsTheMeasurement) {
  HandEyeFilter f(HandEyeFilterOptions{1.0});
  std::mt19937 rng(31);
  f.update(test::randomPose(rng));
  for (int i = 0; i < 100; ++i) {
    const Pose m = test::randomPose(rng);
    EXPECT_EQ(f.update(m), HandEyeFilterUpdate::kUpdated);
    EXPECT_LT((f.estimate()->matrix() - m.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(HandEyeFilter, AZeroHolds) {
  HandEyeFilter f(HandEyeFilterOptions{0.0});
  std::mt19937 rng(32);
  const Pose first = test::randomPose(rng);
  f.update(first);
  for (int i = 0; i < 100; ++i)
    f.update(test::randomPose(rng));
  EXPECT_LT((f.estimate()->matrix() - first.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HandEyeFilter, OneStepFollowsEquations4To6) {
  HandEyeFilter f;  // a = 0.8
  f.update(poseAt(0.0, Vec3(0, 0, 0)));
  f.update(poseAt(1.0, Vec3(1.0, -2.0, 0.5)));
  const Pose e = *f.estimate();
  // eq. 6: p = 0.2 * 0 + 0.8 * p_hat; eq. 4: the angle moves 80 % of the way along the arc.
  EXPECT_TRUE(e.translation().isApprox(Vec3(0.8, -1.6, 0.4), 1e-15));
  EXPECT_NEAR(rotationAngle(e.linear()), 0.8, 1e-12);
  EXPECT_TRUE(e.isApprox(poseAt(0.8, Vec3(0.8, -1.6, 0.4)), 1e-12));
}

TEST(HandEyeFilter, ConvergesGeometricallyToAConstantMeasurement) {
  HandEyeFilter f(HandEyeFilterOptions{0.5});
  f.update(poseAt(0.0, Vec3::Zero()));
  const Pose target = poseAt(0.64, Vec3(0.64, 0, 0));
  for (int n = 1; n <= 6; ++n) {
    f.update(target);
    const double remaining = 0.64 * std::pow(0.5, n);  // (1 - a)^n of the gap
    EXPECT_NEAR(f.estimate()->translation().x(), 0.64 - remaining, 1e-12);
    EXPECT_NEAR(rotationAngle(f.estimate()->linear()), 0.64 - remaining, 1e-12);
  }
}

TEST(HandEyeFilter, KeepsUnitNormOverLongRuns) {
  HandEyeFilter f;
  std::mt19937 rng(33);
  for (int i = 0; i < 10000; ++i) {
    f.update(test::randomPose(rng));
    ASSERT_NEAR(f.state().q_cam_base.norm(), 1.0, 1e-12) << "step " << i;
  }
}

TEST(HandEyeFilter, EqualAndAntipodalQuaternionsGiveNoNan) {
  HandEyeFilter f;
  const Pose m = poseAt(2.0, Vec3(0.1, 0.2, 0.3));
  f.update(m);
  f.update(m);  // Omega = 0
  EXPECT_TRUE(f.estimate()->matrix().allFinite());
  EXPECT_TRUE(f.estimate()->isApprox(m, 1e-12));
  // The same rotation through the antipodal quaternion: the filter must see no motion at all.
  Quat anti(m.linear());
  anti.coeffs() = -anti.coeffs();
  f.update(makePose(anti, m.translation()));
  EXPECT_TRUE(f.estimate()->matrix().allFinite());
  EXPECT_TRUE(f.estimate()->isApprox(m, 1e-12));
  // A half-turn away (Omega = pi / 2 between the quaternions) is still finite.
  f.update(poseAt(2.0 + M_PI, m.translation()));
  EXPECT_TRUE(f.estimate()->matrix().allFinite());
}

TEST(HandEyeFilter, RejectsNonFiniteAndNonRotationMeasurements) {
  HandEyeFilter f;
  const Pose m = poseAt(0.5, Vec3(1, 1, 1));
  f.update(m);
  Pose bad = m;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.update(bad), HandEyeFilterUpdate::kRejectedNonFinite);
  bad = m;
  bad.linear()(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.update(bad), HandEyeFilterUpdate::kRejectedNonFinite);
  bad = m;
  bad.linear() *= 2.0;
  EXPECT_EQ(f.update(bad), HandEyeFilterUpdate::kRejectedNotRotation);
  EXPECT_TRUE(f.estimate()->isApprox(m, 1e-12));
}

TEST(HandEyeFilter, ResetForgetsTheState) {
  HandEyeFilter f;
  f.update(poseAt(0.5, Vec3(1, 1, 1)));
  f.reset();
  EXPECT_FALSE(f.estimate().has_value());
  EXPECT_EQ(f.update(poseAt(0.1, Vec3::Zero())), HandEyeFilterUpdate::kInitialised);
}

// A moving camera: the smoothed hand-eye moves with it, and the smoothing goes on from there (a
// measurement equal to the moved estimate leaves it where it is).
TEST(HandEyeFilter, TheEstimateMovesWithTheCamera) {
  HandEyeFilter f(HandEyeFilterOptions{0.5});
  std::mt19937 rng(7);
  const Pose T_cam_base = test::randomPose(rng);
  const Pose T_camnew_camold = test::randomPose(rng);
  f.moveCamera(T_camnew_camold);  // nothing to move yet
  EXPECT_FALSE(f.estimate().has_value());
  (void)f.update(T_cam_base);
  f.moveCamera(T_camnew_camold);
  ASSERT_TRUE(f.estimate().has_value());
  EXPECT_TRUE(f.estimate()->isApprox(T_camnew_camold * T_cam_base, 1e-12));
  EXPECT_EQ(f.update(T_camnew_camold * T_cam_base), HandEyeFilterUpdate::kUpdated);
  EXPECT_TRUE(f.estimate()->isApprox(T_camnew_camold * T_cam_base, 1e-12));
}

}  // namespace
}  // namespace sarpd::geometry

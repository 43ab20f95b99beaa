#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

Psm classic() {
  return Psm(builtinArm("PSM-Classic"), builtinTool("LND400006"));
}

class IkRoundTrip : public ::testing::TestWithParam<const char*> {};

// IK o FK on 10 000 random reachable configurations per arm, seeded near the truth.
TEST_P(IkRoundTrip, RecoversPoseAndJoints) {
  const std::string arm = GetParam();
  const Psm psm(builtinArm(arm), builtinTool(defaultToolFor(arm)));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  double worst_position = 0.0, worst_rotation = 0.0, worst_joint = 0.0;
  int not_ok = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const PsmJoints q = test::randomJoints(rng, psm);
    const Pose T = psm.tipPose(q);
    PsmJoints seed = q;
    for (double& s : seed)
      s += noise(rng);
    const IkResult r = ik(psm, T, seed);
    if (r.status != IkStatus::kOk) ++not_ok;
    // Independent of what ik() reports: FK of its answer against the target.
    const geometry::PoseDistance d = geometry::poseDistance(psm.tipPose(r.q), T);
    worst_position = std::max(worst_position, d.translation);
    worst_rotation = std::max(worst_rotation, d.rotation);
    for (std::size_t i = 0; i < 6; ++i)
      worst_joint = std::max(worst_joint, std::abs(r.q[i] - q[i]));
    EXPECT_NEAR(r.position_error_m, d.translation, 1e-15);
  }
  EXPECT_EQ(not_ok, 0);
  EXPECT_LT(worst_position, 1e-6);
  EXPECT_LT(worst_rotation, 1e-6);
  EXPECT_LT(worst_joint, 1e-6);
  // In practice the polished closed form is at rounding level.
  EXPECT_LT(worst_position, 1e-12) << "worst position error " << worst_position;
  EXPECT_LT(worst_rotation, 1e-12) << "worst rotation error " << worst_rotation;
  std::cout << arm << ": worst of 10000: position " << worst_position << " m, rotation "
            << worst_rotation << " rad, joints " << worst_joint << "\n";
}

INSTANTIATE_TEST_SUITE_P(Arms, IkRoundTrip, ::testing::Values("PSM-Classic", "PSM-Si"));

TEST(Ik, MixedArmAndToolRoundTrip) {
  const Psm psm(builtinArm("PSM-Classic"), builtinTool("PGF400093"));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 1000; ++trial) {
    const PsmJoints q = test::randomJoints(rng, psm);
    const IkResult r = ik(psm, psm.tipPose(q), q);
    ASSERT_EQ(r.status, IkStatus::kOk);
    for (std::size_t i = 0; i < 6; ++i)
      ASSERT_NEAR(r.q[i], q[i], 1e-9);
  }
}

TEST(Ik, RollTakesTheTurnClosestToTheSeed) {
  // q4 = 2.0 and q4 - 2 pi = -4.283 are both within the roll range +-4.53786.
  const Psm psm = classic();
  PsmJoints q = {0.2, -0.1, 0.12, 2.0, 0.3, -0.4};
  const Pose T = psm.tipPose(q);
  PsmJoints seed = q;
  seed[3] = 1.5;
  IkResult r = ik(psm, T, seed);
  ASSERT_EQ(r.status, IkStatus::kOk);
  EXPECT_NEAR(r.q[3], 2.0, 1e-9);
  seed[3] = -3.9;
  r = ik(psm, T, seed);
  ASSERT_EQ(r.status, IkStatus::kOk);
  EXPECT_NEAR(r.q[3], 2.0 - 2 * kPi, 1e-9);
  // Both are the same pose.
  EXPECT_LT(r.position_error_m, 1e-12);
  EXPECT_LT(r.rotation_error_rad, 1e-12);
  for (std::size_t i : {0u, 1u, 2u, 4u, 5u})
    EXPECT_NEAR(r.q[i], q[i], 1e-9);
  // A turn outside the range is never chosen, however close to the seed: q4 = -4.0 has
  // -4.0 + 2 pi = 2.28 and -4.0 - 2 pi (out of range).
  q[3] = -4.0;
  seed = q;
  seed[3] = -8.0;
  r = ik(psm, psm.tipPose(q), seed);
  ASSERT_EQ(r.status, IkStatus::kOk);
  EXPECT_NEAR(r.q[3], -4.0, 1e-9);
}

TEST(Ik, EmptySeedMeansZeros) {
  const Psm psm = classic();
  const PsmJoints q = {0.2, -0.1, 0.12, 4.0, 0.3, -0.4};  // 4.0 - 2 pi = -2.28 is closer to 0
  const IkResult r = ik(psm, psm.tipPose(q), {});
  ASSERT_EQ(r.status, IkStatus::kOk);
  EXPECT_NEAR(r.q[3], 4.0 - 2 * kPi, 1e-9);
}

TEST(Ik, NonFiniteSeedValuesCountAsZero) {
  const Psm psm = classic();
  const PsmJoints q = {0.2, -0.1, 0.12, 4.0, 0.3, -0.4};
  PsmJoints seed = q;
  seed[3] = std::numeric_limits<double>::quiet_NaN();
  const IkResult r = ik(psm, psm.tipPose(q), seed);
  ASSERT_EQ(r.status, IkStatus::kOk);
  EXPECT_NEAR(r.q[3], 4.0 - 2 * kPi, 1e-9);
}

TEST(Ik, BeyondTheOuterYawLimitIsClamped) {
  // Build the target with q1 = 1.8 > 1.588 on a copy of the arm without that limit.
  ArmDefinition wide = builtinArm("PSM-Classic");
  wide.joints[0].q_max = 3.0;
  const Psm unlimited(wide, builtinTool("LND400006"));
  const Psm psm = classic();
  const PsmJoints q = {1.8, 0.1, 0.15, 0.2, 0.1, 0.1};
  const Pose T = unlimited.tipPose(q);
  const IkResult r = ik(psm, T, q);
  EXPECT_EQ(r.status, IkStatus::kClamped);
  EXPECT_DOUBLE_EQ(r.q[0], 1.588);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_GE(r.q[i], psm.lowerLimits()[i]);
    EXPECT_LE(r.q[i], psm.upperLimits()[i]);
  }
  // The reported errors are those of the clamped pose.
  const geometry::PoseDistance d = geometry::poseDistance(psm.tipPose(r.q), T);
  EXPECT_DOUBLE_EQ(r.position_error_m, d.translation);
  EXPECT_DOUBLE_EQ(r.rotation_error_rad, d.rotation);
  EXPECT_GT(r.position_error_m, 1e-3);
}

TEST(Ik, TooDeepIsClampedAtFullInsertion) {
  // q3 = 0.30 > 0.24: only the insertion differs, so the clamped tip is exactly 0.06 m short
  // along the shaft and the orientation is reached.
  const Psm psm = classic();
  ArmDefinition deep = builtinArm("PSM-Classic");
  deep.joints[2].q_max = 0.5;
  const Psm unlimited(deep, builtinTool("LND400006"));
  const PsmJoints q = {0.3, -0.2, 0.30, 1.0, 0.4, -0.3};
  const IkResult r = ik(psm, unlimited.tipPose(q), q);
  EXPECT_EQ(r.status, IkStatus::kClamped);
  EXPECT_DOUBLE_EQ(r.q[2], 0.24);
  EXPECT_NEAR(r.position_error_m, 0.06, 1e-9);
  EXPECT_NEAR(r.rotation_error_rad, 0.0, 1e-9);
  for (std::size_t i : {0u, 1u, 3u, 4u, 5u})
    EXPECT_NEAR(r.q[i], q[i], 1e-9);
}

TEST(Ik, ShaftEndIsKeptAwayFromTheRcm) {
  // q3 = 0.05 puts the shaft end 0.05 - 0.0156 = 34.4 mm beyond the RCM, under 45 mm: the IK
  // holds it at 45 mm (q3 = 0.0606), 10.6 mm short of the target along the shaft.
  const Psm psm = classic();
  const PsmJoints q = {0.1, 0.1, 0.05, 0.0, 0.2, 0.2};
  const IkResult r = ik(psm, psm.tipPose(q), q);
  EXPECT_EQ(r.status, IkStatus::kClamped);
  EXPECT_NEAR(r.q[2], 0.045 + 0.0156, 1e-12);
  EXPECT_NEAR(r.position_error_m, 0.0106, 1e-9);
  // With the distance relaxed the same target is reached.
  IkOptions relaxed;
  relaxed.min_shaft_end_distance = 0.02;
  const IkResult ok = ik(psm, psm.tipPose(q), q, relaxed);
  EXPECT_EQ(ok.status, IkStatus::kOk);
  EXPECT_NEAR(ok.q[2], 0.05, 1e-9);
}

TEST(Ik, BeyondTheWristPitchLimitIsClamped) {
  ToolDefinition bendy = builtinTool("LND400006");
  bendy.joints[1].q_max = 1.55;
  const Psm unlimited(builtinArm("PSM-Classic"), bendy);
  const Psm psm = classic();
  const PsmJoints q = {0.1, 0.1, 0.15, 0.3, 1.5, 0.2};
  const IkResult r = ik(psm, unlimited.tipPose(q), q);
  EXPECT_EQ(r.status, IkStatus::kClamped);
  EXPECT_LE(r.q[4], 1.39626);
  EXPECT_GT(r.position_error_m + r.rotation_error_rad, 1e-4);
}

TEST(Ik, NonFiniteTargetIsUnreachableAndReturnsTheSeed) {
  const Psm psm = classic();
  const PsmJoints seed = {0.1, 0.2, 0.1, 0.3, 0.4, 0.5};
  Pose T = psm.tipPose(seed);
  T.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const IkResult r = ik(psm, T, seed);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_EQ(r.q, seed);
  EXPECT_TRUE(std::isnan(r.position_error_m));
  T = psm.tipPose(seed);
  T.linear()(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ik(psm, T, seed).status, IkStatus::kUnreachable);
}

TEST(Ik, YawAxisThroughTheRcmFallsBackAndGivesUp) {
  // A tip at the RCM itself with any orientation: the closed form has no x5 (p6 - (p6.z6) z6 = 0)
  // and no configuration with the shaft end 45 mm out can put the tip there.
  const Psm psm = classic();
  const PsmJoints seed = {0.1, 0.2, 0.1, 0.3, 0.4, 0.5};
  const Pose T = geometry::makePose(psm.tipPose(seed).linear(), Vec3::Zero());
  const IkResult r = ik(psm, T, seed);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_EQ(r.q, seed);
  EXPECT_GT(r.position_error_m, 0.01);
}

TEST(Ik, DegenerateTargetReachableByDampedLeastSquares) {
  // Without joint limits on the wrist pitch, the yaw axis can pass through the RCM: with q4 = 0,
  // x5 = sin q5 x3 + cos q5 z3 and p6 = L z3 + a6 x5, the yaw axis y5 = cos q5 x3 - sin q5 z3
  // meets the RCM when p6 is parallel to y5, i.e. L cos q5 + a6 = 0: q5 = acos(-a6 / L) > pi/2.
  ToolDefinition bendy = builtinTool("LND400006");
  bendy.joints[1].q_min = -3.0;
  bendy.joints[1].q_max = 3.0;
  const Psm psm(builtinArm("PSM-Classic"), bendy);
  const double L = 0.1;
  const double q5 = std::acos(-0.0091 / L);
  const PsmJoints q = {0.1, 0.2, psm.insertionForShaftEnd(L), 0.0, q5, 0.3};
  const Pose T = psm.tipPose(q);
  const Vec3 z6 = T.linear().col(0);  // the tip's x is minus the yaw axis
  ASSERT_LT(T.translation().cross(z6).norm(), 1e-12) << "the target is not degenerate";
  PsmJoints seed = q;
  for (double& s : seed)
    s += 0.01;
  const IkResult r = ik(psm, T, seed);
  EXPECT_EQ(r.status, IkStatus::kOk);
  EXPECT_LT(r.position_error_m, 1e-6);
  EXPECT_LT(r.rotation_error_rad, 1e-6);
  const geometry::PoseDistance d = geometry::poseDistance(psm.tipPose(r.q), T);
  EXPECT_LT(d.translation, 1e-6);
}

TEST(Ik, WrongSeedSizeThrows) {
  const Psm psm = classic();
  const std::array<double, 3> seed{};
  EXPECT_THROW((void)ik(psm, Pose::Identity(), seed), Error);
}

TEST(IkOptions, ValidateNamesTheField) {
  IkOptions o;
  EXPECT_NO_THROW(o.validate());
  o.min_shaft_end_distance = -1.0;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("IkOptions.min_shaft_end_distance"), std::string::npos);
  }
  o = IkOptions{};
  o.dls_lambda = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), Error);
  o = IkOptions{};
  o.polish_iterations = -1;
  EXPECT_THROW(o.validate(), Error);
  o = IkOptions{};
  o.accept_position_m = 0.0;
  EXPECT_THROW(o.validate(), Error);
  // ik() validates too.
  EXPECT_THROW((void)ik(classic(), Pose::Identity(), {}, o), Error);
}

TEST(IkStatus, Names) {
  EXPECT_EQ(ikStatusName(IkStatus::kOk), "ok");
  EXPECT_EQ(ikStatusName(IkStatus::kClamped), "clamped");
  EXPECT_EQ(ikStatusName(IkStatus::kUnreachable), "unreachable");
}

}  // namespace
}  // namespace sarpd::kinematics

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/kinematic_errors.hpp>

namespace sarpd::sim {
namespace {

using geometry::Pose;

kinematics::Psm nominalPsm() {
  return {kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")};
}

kinematics::PsmJoints somePose() {
  return {0.2, -0.1, 0.12, 0.3, 0.2, -0.15};
}

TEST(KinematicErrors, ZeroBoundsGiveTheNominalRobot) {
  KinematicErrorOptions o;
  o.joint_offset_max_rad = 0.0;
  o.length_max_m = 0.0;
  o.insertion_scale_max = 0.0;
  o.wrist_coupling_max = 0.0;
  o.wrist_backlash_rad = 0.0;
  const KinematicErrors e = drawKinematicErrors(o, 5, 0);
  const kinematics::Psm nominal = nominalPsm();
  const kinematics::Psm truth = trueKinematics(nominal, e);
  JointTransmission transmission(e, somePose());
  const kinematics::PsmJoints q = transmission.trueJoints(somePose());
  EXPECT_EQ(q, somePose());
  EXPECT_TRUE(truth.tipPose(q).isApprox(nominal.tipPose(q), 1e-15));
}

TEST(KinematicErrors, DrawsStayWithinTheirBoundsAndDifferBySeedAndArm) {
  const KinematicErrorOptions o;
  double max_offset = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    for (std::size_t arm = 0; arm < 2; ++arm) {
      const KinematicErrors e = drawKinematicErrors(o, seed, arm);
      for (std::size_t j = 0; j < 6; ++j) {
        const double bound = j == 2 ? o.length_max_m : o.joint_offset_max_rad;
        EXPECT_LE(std::abs(e.joint_offset[j]), bound);
        if (j != 2) max_offset = std::max(max_offset, std::abs(e.joint_offset[j]));
      }
      for (const double l : {e.insertion_offset, e.shaft_length, e.wrist_length, e.tip_length})
        EXPECT_LE(std::abs(l), o.length_max_m);
      EXPECT_LE(std::abs(e.insertion_scale), o.insertion_scale_max);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          EXPECT_LE(std::abs(e.wrist_coupling(r, c) - (r == c ? 1.0 : 0.0)), o.wrist_coupling_max);
    }
  }
  EXPECT_GT(max_offset, 0.8 * o.joint_offset_max_rad) << "the draws fill the range";
  const KinematicErrors a = drawKinematicErrors(o, 3, 0);
  EXPECT_EQ(a.joint_offset, drawKinematicErrors(o, 3, 0).joint_offset);
  EXPECT_NE(a.joint_offset, drawKinematicErrors(o, 4, 0).joint_offset);
  EXPECT_NE(a.joint_offset, drawKinematicErrors(o, 3, 1).joint_offset);
}

// The point of the errors: no single rigid correction makes the console's FK the robot's, so
// the effective hand-eye changes with the pose.
TEST(KinematicErrors, TheEffectiveHandEyeChangesWithThePose) {
  const kinematics::Psm nominal = nominalPsm();
  const KinematicErrors e = drawKinematicErrors({}, 11, 0);
  const kinematics::Psm truth = trueKinematics(nominal, e);
  const auto correction = [&](const kinematics::PsmJoints& motors) {
    JointTransmission t(e, motors);
    const kinematics::PsmJoints q = t.trueJoints(motors);
    // T_true = C * T_nominal: C is what a hand-eye would have to absorb at this pose.
    return Pose(truth.tipPose(q) * nominal.tipPose(motors).inverse());
  };
  const Pose c1 = correction(somePose());
  const Pose c2 = correction({-0.3, 0.25, 0.16, -0.5, -0.3, 0.4});
  const double shift_mm = 1e3 * (c1.translation() - c2.translation()).norm();
  EXPECT_GT(shift_mm, 0.3) << "the correction moves with the pose";
  EXPECT_LT(shift_mm, 10.0) << "but by what such small errors can";
  const double tip_mm =
      1e3 * (truth.tipPose(JointTransmission(e, somePose()).trueJoints(somePose())).translation() -
             nominal.tipPose(somePose()).translation())
                .norm();
  EXPECT_GT(tip_mm, 0.2);
  EXPECT_LT(tip_mm, 8.0);
}

// The wrist's play: reversing a motor by less than the backlash leaves the link where it was;
// going on moves it again, half the play behind the motor.
TEST(KinematicErrors, WristBacklashHoldsTheLinkUntilThePlayIsTakenUp) {
  KinematicErrorOptions o;
  o.joint_offset_max_rad = 0.0;
  o.length_max_m = 0.0;
  o.insertion_scale_max = 0.0;
  o.wrist_coupling_max = 0.0;
  o.wrist_backlash_rad = 0.02;
  const KinematicErrors e = drawKinematicErrors(o, 1, 0);
  kinematics::PsmJoints m{};
  JointTransmission t(e, m);
  for (int i = 0; i <= 100; ++i) {
    m[4] = 0.001 * i;
    (void)t.trueJoints(m);
  }
  const double forward = t.trueJoints(m)[4];
  EXPECT_NEAR(forward, 0.1 - 0.01, 1e-12) << "half the play behind the motor";
  m[4] = 0.1 - 0.015;  // back by less than the play
  EXPECT_NEAR(t.trueJoints(m)[4], forward, 1e-12);
  m[4] = 0.05;
  EXPECT_NEAR(t.trueJoints(m)[4], 0.05 + 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(t.trueJoints(m)[3], 0.0) << "no play in the roll";
}

TEST(KinematicErrors, OptionsNameTheBadField) {
  KinematicErrorOptions o;
  o.length_max_m = -1.0;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("KinematicErrorOptions.length_max_m"), std::string::npos)
        << e.what();
  }
  o = {};
  o.joint_offset_max_rad = std::nan("");
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace sarpd::sim

// One arm's master side (arm_teleop.hpp): the start (known, or from the measured joints), the
// mapping and the predictor on what is sent, the refusal of bad input, the clutch, an arm the
// robot does not take commands for, and the predicted tips kept to compare frames with.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sarpd/console/arm_teleop.hpp>

namespace sarpd::console {
namespace {

using geometry::Pose;
using teleop::MasterSample;

constexpr TimeNs kMs = 1'000'000;

const kinematics::PsmJoints kStartQ{0.1, -0.1, 0.12, 0.3, 0.2, -0.1};

ConsoleArm arm(bool known_start) {
  ConsoleArm a;
  a.name = "PSM1";
  if (known_start) {
    const kinematics::Psm psm = a.psm();
    a.start = ArmStart{.q = kStartQ, .jaw = 0.4, .T_base_tip = psm.tipPose(kStartQ)};
  }
  return a;
}

MasterSample sample(TimeNs t, double x_m, bool clutch = false) {
  MasterSample s;
  s.stamp = t;
  s.T_display_master = Pose::Identity();
  s.T_display_master.translation() = geometry::Vec3(x_m, 0.0, 0.3);
  s.gripper = 0.4;
  s.clutch_pressed = clutch;
  return s;
}

TEST(ArmTeleop, AKnownStartFollowsAtOnceFromItsSetpoint) {
  ArmTeleop teleop(arm(true), {}, 10 * kMs);
  ASSERT_TRUE(teleop.started());
  const ArmCommand c = teleop.master(sample(10 * kMs, 0.0));
  ASSERT_TRUE(c.target);
  EXPECT_EQ(c.status, CommandStatus::kFollowing);
  EXPECT_EQ(c.mapping, teleop::MappingStatus::kEngaged);
  // Engaging does not move the slave: the target is the start pose.
  EXPECT_TRUE(c.target->T_base_tip.isApprox(teleop.psm().tipPose(kStartQ), 1e-12));
  // 10 mm of the master is 2 mm of the slave (scale 0.2, eq. 1); the predictor follows.
  const ArmCommand moved = teleop.master(sample(20 * kMs, 0.01));
  ASSERT_TRUE(moved.target);
  EXPECT_NEAR((moved.target->T_base_tip.translation() - c.target->T_base_tip.translation()).norm(),
              0.002, 1e-9);
  EXPECT_NEAR(
      (teleop.prediction().T_base_tip.translation() - moved.target->T_base_tip.translation())
          .norm(),
      0.0, 1e-6);
}

TEST(ArmTeleop, WithoutAStartItWaitsForTheMeasuredJoints) {
  ArmTeleop teleop(arm(false), {}, 10 * kMs);
  EXPECT_FALSE(teleop.started());
  const ArmCommand before = teleop.master(sample(10 * kMs, 0.0));
  EXPECT_FALSE(before.target);
  EXPECT_EQ(before.status, CommandStatus::kWaitingForJoints);
  const kinematics::PsmJoints q{-0.2, 0.1, 0.14, -0.3, 0.1, 0.2};
  EXPECT_TRUE(teleop.measured(q, 0.2));
  EXPECT_FALSE(teleop.measured(kStartQ, 0.4));  // started already: later joints change nothing
  EXPECT_TRUE(teleop.prediction().T_base_tip.isApprox(teleop.psm().tipPose(q), 1e-12));
  const ArmCommand after = teleop.master(sample(20 * kMs, 0.0));
  ASSERT_TRUE(after.target);
  EXPECT_TRUE(after.target->T_base_tip.isApprox(teleop.psm().tipPose(q), 1e-12));
  // A restarted robot side: it waits again, then follows from where the robot is now.
  teleop.resync();
  EXPECT_FALSE(teleop.master(sample(30 * kMs, 0.0)).target);
  EXPECT_TRUE(teleop.measured(kStartQ, 0.4));
  const ArmCommand again = teleop.master(sample(40 * kMs, 0.0));
  ASSERT_TRUE(again.target);
  EXPECT_TRUE(again.target->T_base_tip.isApprox(teleop.psm().tipPose(kStartQ), 1e-12));
}

TEST(ArmTeleop, ARefusedSampleSendsTheLastGoodTargetAgainStampedWithItsTime) {
  ArmTeleop teleop(arm(true), {}, 10 * kMs);
  const ArmCommand good = teleop.master(sample(10 * kMs, 0.0));
  ASSERT_TRUE(teleop.master(sample(20 * kMs, 0.01)).target);
  MasterSample bad = sample(30 * kMs, 0.02);
  bad.T_display_master.matrix()(0, 3) = std::numeric_limits<double>::quiet_NaN();
  const ArmCommand refused = teleop.master(bad);
  ASSERT_TRUE(refused.target);
  EXPECT_EQ(refused.status, CommandStatus::kRefused);
  EXPECT_EQ(refused.mapping, teleop::MappingStatus::kRejectedNonFinite);
  EXPECT_EQ(refused.target->stamp, 30 * kMs);
  EXPECT_TRUE(refused.target->T_base_tip.matrix().allFinite());
  EXPECT_EQ(teleop.refused(), 1U);
  // The same pose as the last good one (2 mm from the start), not the NaN.
  EXPECT_NEAR(
      (refused.target->T_base_tip.translation() - good.target->T_base_tip.translation()).norm(),
      0.002, 1e-9);
  // An input no newer than the last one sent gets nothing.
  const ArmCommand old = teleop.master(sample(25 * kMs, 0.0));
  EXPECT_FALSE(old.target);
  EXPECT_EQ(old.status, CommandStatus::kRefused);
  EXPECT_EQ(teleop.refused(), 2U);
}

TEST(ArmTeleop, TheClutchHoldsTheTargetAndReleasingItDoesNotJump) {
  ArmTeleop teleop(arm(true), {}, 10 * kMs);
  ASSERT_TRUE(teleop.master(sample(10 * kMs, 0.0)).target);
  const ArmCommand held = teleop.master(sample(20 * kMs, 0.05, true));
  ASSERT_TRUE(held.target);
  EXPECT_EQ(held.status, CommandStatus::kHolding);
  EXPECT_TRUE(held.target->T_base_tip.isApprox(teleop.psm().tipPose(kStartQ), 1e-12));
  // Released 50 mm further: re-engaged there, the slave where it was.
  const ArmCommand released = teleop.master(sample(30 * kMs, 0.05));
  ASSERT_TRUE(released.target);
  EXPECT_EQ(released.mapping, teleop::MappingStatus::kEngaged);
  EXPECT_TRUE(released.target->T_base_tip.isApprox(teleop.psm().tipPose(kStartQ), 1e-12));
}

TEST(ArmTeleop, AnArmTheRobotDoesNotTakeCommandsForGetsNone) {
  ArmTeleop teleop(arm(true), {}, 10 * kMs);
  teleop.setState({.state = OperatingState::kDisabled, .homed = true});
  EXPECT_FALSE(teleop.started());  // resynced: it starts again from its joints
  const ArmCommand c = teleop.master(sample(10 * kMs, 0.0));
  EXPECT_FALSE(c.target);
  EXPECT_EQ(c.status, CommandStatus::kArmNotReady);
  EXPECT_FALSE(teleop.measured(kStartQ, 0.4));  // no start while not ready
  teleop.setState({.state = OperatingState::kEnabled, .homed = false});
  EXPECT_EQ(teleop.target({.stamp = 20 * kMs, .T_base_tip = Pose::Identity(), .jaw = 0.0}).status,
            CommandStatus::kArmNotReady);
  teleop.setState({.state = OperatingState::kEnabled, .homed = true});
  EXPECT_EQ(teleop.master(sample(30 * kMs, 0.0)).status, CommandStatus::kWaitingForJoints);
  EXPECT_TRUE(teleop.measured(kStartQ, 0.4));
  EXPECT_TRUE(teleop.master(sample(40 * kMs, 0.0)).target);
}

TEST(ArmTeleop, TargetsAreSentAsTheyAreAndANonFiniteOneIsRefused) {
  ArmTeleop teleop(arm(true), {}, 10 * kMs);
  Pose T = teleop.psm().tipPose(kStartQ);
  T.translation().z() += 0.003;
  const ArmCommand c = teleop.target({.stamp = 10 * kMs, .T_base_tip = T, .jaw = 0.3});
  ASSERT_TRUE(c.target);
  EXPECT_FALSE(c.mapping);
  EXPECT_TRUE(c.target->T_base_tip.isApprox(T));
  Pose nan = T;
  nan.matrix()(1, 3) = std::numeric_limits<double>::infinity();
  const ArmCommand refused = teleop.target({.stamp = 20 * kMs, .T_base_tip = nan, .jaw = 0.3});
  ASSERT_TRUE(refused.target);
  EXPECT_EQ(refused.status, CommandStatus::kRefused);
  EXPECT_TRUE(refused.target->T_base_tip.isApprox(T));
  EXPECT_EQ(refused.target->stamp, 20 * kMs);
}

TEST(ArmTeleop, ThePredictedTipOfAMomentIsTheLastInputAtOrBeforeIt) {
  ArmTeleop teleop(arm(true), {}, 1000 * kMs);
  EXPECT_FALSE(teleop.predictedTipAt(0));
  std::vector<geometry::Vec3> tips;
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(teleop.master(sample(i * 10 * kMs, 0.01 * i)).target);
    tips.push_back(teleop.prediction().T_base_tip.translation());
  }
  EXPECT_FALSE(teleop.predictedTipAt(5 * kMs));  // before the first input
  EXPECT_TRUE(teleop.predictedTipAt(35 * kMs)->isApprox(tips[2]));
  EXPECT_TRUE(teleop.predictedTipAt(40 * kMs)->isApprox(tips[3]));
  // What is older than the moment asked for last is forgotten.
  EXPECT_FALSE(teleop.predictedTipAt(25 * kMs));
  EXPECT_TRUE(teleop.predictedTipAt(1000 * kMs)->isApprox(tips[4]));
}

TEST(ArmTeleop, ThePredictedTipsOfTheLastSecondsOnlyAreKept) {
  ArmTeleop teleop(arm(true), {}, 100 * kMs);
  for (int i = 1; i <= 50; ++i)
    ASSERT_TRUE(teleop.master(sample(i * 10 * kMs, 0.001 * i)).target);
  // At 500 ms, inputs older than 400 ms are gone: 300 ms has no input at or before it left.
  EXPECT_FALSE(teleop.predictedTipAt(300 * kMs));
  EXPECT_TRUE(teleop.predictedTipAt(420 * kMs));
}

}  // namespace
}  // namespace sarpd::console

#include <limits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/teleop/slave_servo.hpp>

#include "test_psm.hpp"

namespace sarpd::teleop {
namespace {

using geometry::Vec3;

TEST(SlaveServo, ReachesAReachableTarget) {
  const kinematics::Psm psm = test::classicLnd();
  const PsmJoints q_goal{0.2, -0.1, 0.16, 0.5, -0.3, 0.25};
  const SlaveTarget target{1, psm.tipPose(q_goal), 0.4};
  const ServoStep s = servoStep(psm, {}, test::homeJoints(), 0.0, target, 1e-3);
  EXPECT_EQ(s.status, ServoStatus::kOk);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(s.q[i], q_goal[i], 1e-9) << i;
  EXPECT_EQ(s.jaw, 0.4);
}

TEST(SlaveServo, JawIsClampedToTheToolLimits) {
  const kinematics::Psm psm = test::classicLnd();
  const SlaveTarget target{1, psm.tipPose(test::homeJoints()), 5.0};
  EXPECT_EQ(servoStep(psm, {}, test::homeJoints(), 0.0, target, 1e-3).jaw, psm.tool().jaw_max);
}

TEST(SlaveServo, VelocityLimitSlowsTheJoints) {
  const kinematics::Psm psm = test::classicLnd();
  SlaveServoOptions o;
  o.max_joint_velocity = {0.5, 0.5, 0.1, 1.0, 1.0, 1.0};
  PsmJoints q_goal = test::homeJoints();
  q_goal[0] += 0.01;  // 10 ms at 0.5 rad/s would be 0.005
  const SlaveTarget target{1, psm.tipPose(q_goal), 0.0};
  const ServoStep s = servoStep(psm, o, test::homeJoints(), 0.0, target, 0.01);
  EXPECT_EQ(s.status, ServoStatus::kVelocityLimited);
  EXPECT_NEAR(s.q[0], test::homeJoints()[0] + 0.005, 1e-9);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_LE(std::abs(s.q[i] - test::homeJoints()[i]), o.max_joint_velocity[i] * 0.01 + 1e-12);
  }
}

TEST(SlaveServo, OutOfLimitTargetIsClamped) {
  const kinematics::Psm psm = test::classicLnd();
  PsmJoints q_goal = test::homeJoints();
  q_goal[1] = psm.upperLimits()[1] + 0.2;  // outer pitch beyond its limit
  const SlaveTarget target{1, psm.tipPose(q_goal), 0.0};
  const ServoStep s = servoStep(psm, {}, test::homeJoints(), 0.0, target, 1e-3);
  EXPECT_EQ(s.status, ServoStatus::kClamped);
  EXPECT_LE(s.q[1], psm.upperLimits()[1] + 1e-12);
}

TEST(SlaveServo, NonFiniteTargetHoldsJointsAndJaw) {
  const kinematics::Psm psm = test::classicLnd();
  SlaveTarget target{1, psm.tipPose(test::homeJoints()), 0.3};
  target.T_base_tip.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const ServoStep s = servoStep(psm, {}, test::homeJoints(), 0.7, target, 1e-3);
  EXPECT_EQ(s.status, ServoStatus::kUnreachable);
  EXPECT_EQ(s.q, test::homeJoints());
  EXPECT_EQ(s.jaw, 0.7);
  target = SlaveTarget{2, psm.tipPose(test::homeJoints()), std::numeric_limits<double>::infinity()};
  EXPECT_EQ(servoStep(psm, {}, test::homeJoints(), 0.7, target, 1e-3).status,
            ServoStatus::kUnreachable);
}

TEST(SlaveServo, ValidateNamesTheField) {
  SlaveServoOptions o;
  o.max_joint_velocity[3] = -1.0;
  try {
    o.validate();
    FAIL() << "accepted a negative velocity limit";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SlaveServoOptions.max_joint_velocity[3]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sarpd::teleop

#include <cmath>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/simulated_psm.hpp>

#include "test_psm.hpp"

namespace sarpd::teleop {
namespace {

TEST(SimulatedPsm, WithoutLagTheJointsAreTheSetpoint) {
  const kinematics::Psm psm = test::classicLnd();
  SimulatedPsm slave(psm, {}, test::homeJoints(), 0.0);
  const kinematics::PsmJoints q_goal{0.15, -0.05, 0.14, 0.1, 0.3, 0.2};
  EXPECT_EQ(slave.servo({1, psm.tipPose(q_goal), 0.2}), ServoStatus::kOk);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(slave.measuredJoints()[i], q_goal[i], 1e-9);
  EXPECT_TRUE(slave.measuredTipPose().isApprox(psm.tipPose(q_goal), 1e-9));
  EXPECT_EQ(slave.measuredJaw(), 0.2);
}

TEST(SimulatedPsm, LagFollowsAFirstOrderResponse) {
  const kinematics::Psm psm = test::classicLnd();
  SimulatedPsmOptions o;
  o.lag_time_constant_s = {0, 0, 0, 0.05, 0.05, 0.05};  // cable stretch on the wrist
  SimulatedPsm slave(psm, o, test::homeJoints(), 0.0);
  kinematics::PsmJoints q_goal = test::homeJoints();
  q_goal[4] += 0.2;
  slave.servo({1, psm.tipPose(q_goal), 0.0});
  EXPECT_NEAR(slave.setpointJoints()[4], q_goal[4], 1e-9);
  EXPECT_EQ(slave.measuredJoints()[4], test::homeJoints()[4]);  // not moved yet
  // After one time constant, 1 - 1/e of the step, whatever the step size.
  for (int i = 0; i < 50; ++i)
    slave.step(1e-3);
  const double expected = test::homeJoints()[4] + 0.2 * (1.0 - std::exp(-1.0));
  EXPECT_NEAR(slave.measuredJoints()[4], expected, 1e-9);
  // The joints without lag are at the setpoint already.
  EXPECT_NEAR(slave.measuredJoints()[0], q_goal[0], 1e-9);
}

TEST(SimulatedPsm, IgnoresStaleCommands) {
  const kinematics::Psm psm = test::classicLnd();
  SimulatedPsm slave(psm, {}, test::homeJoints(), 0.0);
  kinematics::PsmJoints q_goal = test::homeJoints();
  q_goal[0] += 0.05;
  slave.servo({10, psm.tipPose(q_goal), 0.0});
  const kinematics::PsmJoints after = slave.measuredJoints();
  slave.servo({5, psm.tipPose(test::homeJoints()), 0.0});
  EXPECT_EQ(slave.measuredJoints(), after);
}

TEST(SimulatedPsm, ValidateNamesTheField) {
  SimulatedPsmOptions o;
  o.lag_time_constant_s[5] = -0.1;
  try {
    SimulatedPsm slave(test::classicLnd(), o, test::homeJoints(), 0.0);
    FAIL() << "accepted a negative time constant";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SimulatedPsmOptions.lag_time_constant_s[5]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sarpd::teleop

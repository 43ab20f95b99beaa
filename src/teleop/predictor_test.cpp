#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/simulated_psm.hpp>

#include "test_psm.hpp"

namespace sarpd::teleop {
namespace {

using geometry::Vec3;

SlaveTarget offsetTarget(const kinematics::Psm& psm, TimeNs t, const Vec3& dp) {
  Pose T = psm.tipPose(test::homeJoints());
  T.translation() += dp;
  return {t, T, 0.1};
}

TEST(Predictor, PredictsIkOfTheTargetSeededWithThePreviousPrediction) {
  const kinematics::Psm psm = test::classicLnd();
  Predictor p(psm, {}, test::homeJoints(), 0.0);
  for (int n = 1; n <= 200; ++n) {
    const double s = 0.01 * std::sin(0.05 * n);
    const SlaveTarget target = offsetTarget(psm, n, Vec3(s, -s, 0.5 * s));
    const kinematics::PsmJoints seed = p.current().q;
    const Prediction& pred = p.update(target);
    const kinematics::IkResult ik = kinematics::ik(psm, target.T_base_tip, seed);
    EXPECT_EQ(pred.status, ServoStatus::kOk);
    EXPECT_FALSE(pred.diverges);
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_EQ(pred.q[i], ik.q[i]);
    EXPECT_LT(pred.position_error_m, 1e-9);
    EXPECT_EQ(pred.stamp, n);
  }
}

TEST(Predictor, FlagsWhenTheSlaveCannotFollow) {
  const kinematics::Psm psm = test::classicLnd();
  Predictor p(psm, {}, test::homeJoints(), 0.0);
  kinematics::PsmJoints q_far = test::homeJoints();
  q_far[1] = psm.upperLimits()[1] + 0.3;
  const Prediction& pred = p.update({1, psm.tipPose(q_far), 0.0});
  EXPECT_EQ(pred.status, ServoStatus::kClamped);
  EXPECT_TRUE(pred.diverges);
  EXPECT_GT(pred.position_error_m, 1e-3);
  EXPECT_LE(pred.q[1], psm.upperLimits()[1] + 1e-12);
}

TEST(Predictor, HoldsTheLastValidPredictionOnIkFailure) {
  const kinematics::Psm psm = test::classicLnd();
  Predictor p(psm, {}, test::homeJoints(), 0.0);
  const Prediction good = p.update(offsetTarget(psm, 1, Vec3(0.002, 0.0, 0.0)));
  SlaveTarget bad = offsetTarget(psm, 2, Vec3::Zero());
  bad.T_base_tip.translation().z() = std::numeric_limits<double>::quiet_NaN();
  const Prediction& held = p.update(bad);
  EXPECT_EQ(held.status, ServoStatus::kUnreachable);
  EXPECT_TRUE(held.diverges);
  EXPECT_EQ(held.q, good.q);
  EXPECT_TRUE(held.T_base_tip.isApprox(good.T_base_tip, 0.0));
  EXPECT_TRUE(held.T_base_tip.matrix().allFinite());
  // Recovers with the next good target.
  EXPECT_EQ(p.update(offsetTarget(psm, 3, Vec3(0.001, 0.0, 0.0))).status, ServoStatus::kOk);
}

TEST(Predictor, IgnoresOlderTargets) {
  const kinematics::Psm psm = test::classicLnd();
  Predictor p(psm, {}, test::homeJoints(), 0.0);
  const Prediction first = p.update(offsetTarget(psm, 10, Vec3(0.002, 0.0, 0.0)));
  const Prediction& again = p.update(offsetTarget(psm, 9, Vec3(-0.01, 0.0, 0.0)));
  EXPECT_EQ(again.q, first.q);
  EXPECT_EQ(again.stamp, 10);
}

TEST(Predictor, MatchesAVelocityLimitedSlave) {
  const kinematics::Psm psm = test::classicLnd();
  SlaveServoOptions servo;
  servo.max_joint_velocity = {0.3, 0.3, 0.05, 2.0, 2.0, 2.0};
  PredictorOptions po;
  po.servo = servo;
  SimulatedPsmOptions so;
  so.servo = servo;
  Predictor p(psm, po, test::homeJoints(), 0.0);
  SimulatedPsm slave(psm, so, test::homeJoints(), 0.0);
  bool limited = false;
  for (int n = 1; n <= 300; ++n) {
    // A fast move: 3 cm in 0.1 s, beyond the velocity limits.
    const double s = 0.03 * std::min(1.0, n / 100.0);
    const SlaveTarget target = offsetTarget(psm, n * 1'000'000, Vec3(s, 0.0, 0.0));
    const Prediction& pred = p.update(target);
    slave.servo(target);
    slave.step(1e-3);
    limited = limited || pred.status == ServoStatus::kVelocityLimited;
    for (std::size_t i = 0; i < 6; ++i)
      ASSERT_NEAR(pred.q[i], slave.measuredJoints()[i], 1e-12);
  }
  EXPECT_TRUE(limited);
}

TEST(Predictor, ValidateNamesTheField) {
  PredictorOptions o;
  o.divergence_position_m = -1.0;
  EXPECT_THROW(o.validate(), Error);
  try {
    Predictor p(test::classicLnd(), o, test::homeJoints(), 0.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("PredictorOptions.divergence_position_m"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace sarpd::teleop

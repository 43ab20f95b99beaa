#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/dh.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

using test::posesNear;

// The DH transform built from its four elementary motions with Eigen, independently of the
// multiplied-out form in dh.cpp.
Pose reference(const DhJoint& j, double q) {
  const bool rev = j.type == JointType::kRevolute;
  const double theta = rev ? j.theta + j.offset + q : j.theta;
  const double d = rev ? j.d : j.d + j.offset + q;
  Pose T = Pose::Identity();
  T.rotate(Eigen::AngleAxisd(j.alpha, Vec3::UnitX()));
  T.translate(Vec3(j.a, 0.0, 0.0));
  T.rotate(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  T.translate(Vec3(0.0, 0.0, d));
  return T;
}

DhJoint randomJoint(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  DhJoint j;
  j.type = u(rng) > 0.0 ? JointType::kRevolute : JointType::kPrismatic;
  j.alpha = u(rng);
  j.a = 0.1 * u(rng);
  j.theta = u(rng);
  j.d = 0.1 * u(rng);
  j.offset = 0.5 * u(rng);
  return j;
}

TEST(DhTransform, MatchesElementaryMotions) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const DhJoint j = randomJoint(rng);
    const double q = u(rng);
    EXPECT_TRUE(posesNear(dhTransform(j, q), reference(j, q), 1e-14));
  }
}

TEST(DhTransform, RevoluteTurnsAboutZPrismaticSlidesAlongZ) {
  // alpha = pi/2, a = 0.1: RotX(pi/2) maps z to -y, so a prismatic joint at q slides its frame
  // to (0.1, -(d + offset + q), 0); a revolute one keeps the origin at (0.1, -d, 0).
  DhJoint j;
  j.alpha = std::numbers::pi / 2;
  j.a = 0.1;
  j.d = 0.02;
  j.offset = 0.01;
  j.type = JointType::kPrismatic;
  EXPECT_TRUE(test::vectorsNear(dhTransform(j, 0.3).translation(), Vec3(0.1, -0.33, 0.0), 1e-15));
  j.type = JointType::kRevolute;
  EXPECT_TRUE(test::vectorsNear(dhTransform(j, 0.3).translation(), Vec3(0.1, -0.02, 0.0), 1e-15));
  // theta_total = 0.31: the new x axis is RotX(pi/2) (cos 0.31, sin 0.31, 0).
  EXPECT_TRUE(test::vectorsNear(dhTransform(j, 0.3).linear().col(0),
                                Vec3(std::cos(0.31), 0.0, std::sin(0.31)), 1e-15));
  EXPECT_DOUBLE_EQ(j.constantPart(), 0.01);
  j.type = JointType::kPrismatic;
  EXPECT_DOUBLE_EQ(j.constantPart(), 0.03);
  EXPECT_EQ(jointTypeName(JointType::kRevolute), "revolute");
  EXPECT_EQ(jointTypeName(JointType::kPrismatic), "prismatic");
}

DhChain randomChain(std::mt19937& rng, std::size_t n) {
  DhChain c;
  for (std::size_t i = 0; i < n; ++i)
    c.joints.push_back(randomJoint(rng));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  c.T_last_tip = geometry::se3Exp(
      (Vec6() << 0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng), u(rng), u(rng), u(rng)).finished());
  return c;
}

TEST(ForwardKinematics, EveryLinkFrameIsTheProductSoFar) {
  std::mt19937 rng(2);
  const DhChain chain = randomChain(rng, 5);
  const std::vector<double> q = {0.1, -0.2, 0.3, 0.4, -0.5};
  const ChainFk fk = forwardKinematics(chain, q);
  ASSERT_EQ(fk.T_base_link.size(), 5u);
  Pose T = Pose::Identity();
  for (std::size_t i = 0; i < 5; ++i) {
    T = T * reference(chain.joints[i], q[i]);
    EXPECT_TRUE(posesNear(fk.T_base_link[i], T, 1e-14));
  }
  EXPECT_TRUE(posesNear(fk.T_base_tip, T * chain.T_last_tip, 1e-14));
}

TEST(ForwardKinematics, WrongJointCountThrows) {
  std::mt19937 rng(3);
  const DhChain chain = randomChain(rng, 3);
  const std::vector<double> q = {0.1, 0.2};
  EXPECT_THROW((void)forwardKinematics(chain, q), Error);
}

TEST(ForwardKinematics, TipJacobianMatchesFiniteDifferences) {
  // Random chains with mixed revolute and prismatic joints and a random tool-tip offset.
  EXPECT_TRUE(sarpd::testing::checkJacobians("forwardKinematics J_tip_q", [](std::mt19937& rng) {
    const std::size_t n = 1 + rng() % 7;
    const DhChain chain = randomChain(rng, n);
    const Eigen::VectorXd qv =
        sarpd::testing::uniformVector(rng, static_cast<Eigen::Index>(n), -3.0, 3.0);
    const std::vector<double> q(qv.data(), qv.data() + qv.size());
    TipJacobian J;
    const Pose T = forwardKinematics(chain, q, &J).T_base_tip;
    sarpd::testing::JacobianCase c;
    c.analytic = J;
    c.tangent_map = [chain, q, T](const Eigen::VectorXd& dq) -> Eigen::VectorXd {
      std::vector<double> qd = q;
      for (std::size_t i = 0; i < qd.size(); ++i)
        qd[i] += dq[static_cast<Eigen::Index>(i)];
      return geometry::se3Minus(forwardKinematics(chain, qd).T_base_tip, T);
    };
    c.description = std::to_string(n) + " joints";
    return c;
  }));
}

}  // namespace
}  // namespace sarpd::kinematics

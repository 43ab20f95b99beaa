#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

using test::posesNear;
using test::vectorsNear;

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;
// Classic arm with the Classic needle driver: the shaft end is L = q3 - 0.4318 + 0.4162
// = q3 - 0.0156 from the RCM; the yaw axis is a6 = 0.0091 beyond the pitch axis.
constexpr double kShaftAtZero = -0.0156;
constexpr double kA6 = 0.0091;

Psm classic() {
  return Psm(builtinArm("PSM-Classic"), builtinTool("LND400006"));
}

Mat3 rows(double a, double b, double c, double d, double e, double f, double g, double h,
          double i) {
  Mat3 R;
  R << a, b, c, d, e, f, g, h, i;
  return R;
}

// Hand derivation for q1 = q2 = 0 (docs/kinematics.md's table, T = RotX(alpha) TransX(a)
// RotZ(theta) TransZ(d)):
//   R_01 = RotX(pi/2) RotZ(pi/2)   = [0 -1 0; 0 0 -1; 1 0 0]
//   R_12 = RotX(-pi/2) RotZ(-pi/2) = [0 1 0; 0 0 1; 1 0 0]
//   R_02 = R_01 R_12               = [0 0 -1; -1 0 0; 0 1 0]
//   R_03 = R_02 RotX(pi/2)         = [0 -1 0; -1 0 0; 0 0 -1]      so the shaft z3 = (0, 0, -1)
// and the pitch point is p4 = p5 = (q3 - 0.0156) z3.
TEST(PsmFk, HandComputedStraightDown) {
  // q = (0, 0, 0.1, 0, 0, 0). R_34 = I; R_45 = R_56 = RotX(-pi/2) RotZ(-pi/2) = [0 1 0; 0 0 1; 1 0
  // 0]
  //   R_05 = R_03 R_45 = [0 0 -1; 0 -1 0; -1 0 0]   (x5 = (0, 0, -1): the wrist is straight)
  //   R_06 = R_05 R_56 = [-1 0 0; 0 0 -1; 0 -1 0]
  //   R_tip = R_06 [0 -1 0; 0 0 1; -1 0 0] = [0 1 0; 1 0 0; 0 0 -1]
  //   p_tip = p6 = p5 + a6 x5 = (0, 0, -(0.0844 + 0.0091)).
  const Psm psm = classic();
  const PsmJoints q = {0.0, 0.0, 0.1, 0.0, 0.0, 0.0};
  const PsmFk fk = psm.fk(q);
  const double L = 0.1 + kShaftAtZero;
  EXPECT_TRUE(posesNear(fk.link(PsmLink::kOuterYaw),
                        geometry::makePose(rows(0, -1, 0, 0, 0, -1, 1, 0, 0), Vec3::Zero()), kTol));
  EXPECT_TRUE(posesNear(fk.link(PsmLink::kOuterPitch),
                        geometry::makePose(rows(0, 0, -1, -1, 0, 0, 0, 1, 0), Vec3::Zero()), kTol));
  EXPECT_TRUE(posesNear(
      fk.link(PsmLink::kInsertion),
      geometry::makePose(rows(0, -1, 0, -1, 0, 0, 0, 0, -1), Vec3(0, 0, -(0.1 - 0.4318))), kTol));
  EXPECT_TRUE(posesNear(fk.link(PsmLink::kRoll),
                        geometry::makePose(rows(0, -1, 0, -1, 0, 0, 0, 0, -1), Vec3(0, 0, -L)),
                        kTol));
  EXPECT_TRUE(posesNear(fk.link(PsmLink::kWristPitch),
                        geometry::makePose(rows(0, 0, -1, 0, -1, 0, -1, 0, 0), Vec3(0, 0, -L)),
                        kTol));
  EXPECT_TRUE(posesNear(
      fk.link(PsmLink::kWristYaw),
      geometry::makePose(rows(-1, 0, 0, 0, 0, -1, 0, -1, 0), Vec3(0, 0, -L - kA6)), kTol));
  EXPECT_TRUE(posesNear(fk.T_base_tip(),
                        geometry::makePose(rows(0, 1, 0, 1, 0, 0, 0, 0, -1), Vec3(0, 0, -L - kA6)),
                        kTol));
}

TEST(PsmFk, HandComputedRolledAndPitched) {
  // q = (0, 0, 0.2, pi/2, pi/4, 0), c = s = sqrt(2)/2:
  //   R_04 = R_03 RotZ(pi/2) = [-1 0 0; 0 1 0; 0 0 -1]
  //   R_45 = RotX(-pi/2) RotZ(-pi/4) = [c s 0; 0 0 1; s -c 0]
  //   R_05 = [-c -s 0; 0 0 1; -s c 0]       (x5 = (-c, 0, -s))
  //   R_06 = R_05 [0 1 0; 0 0 1; 1 0 0] = [0 -c -s; 1 0 0; 0 -s c]
  //   R_tip = R_06 [0 -1 0; 0 0 1; -1 0 0] = [s 0 -c; 0 -1 0; -c 0 -s]
  //   p_tip = L z3 + a6 x5 = (-a6 c, 0, -L - a6 s), L = 0.2 - 0.0156.
  const Psm psm = classic();
  const PsmJoints q = {0.0, 0.0, 0.2, kPi / 2, kPi / 4, 0.0};
  const double c = std::sqrt(0.5);
  const double s = c;
  const double L = 0.2 + kShaftAtZero;
  const PsmFk fk = psm.fk(q);
  EXPECT_TRUE(posesNear(fk.link(PsmLink::kWristPitch),
                        geometry::makePose(rows(-c, -s, 0, 0, 0, 1, -s, c, 0), Vec3(0, 0, -L)),
                        kTol));
  EXPECT_TRUE(posesNear(
      fk.T_base_tip(),
      geometry::makePose(rows(s, 0, -c, 0, -1, 0, -c, 0, -s), Vec3(-kA6 * c, 0, -L - kA6 * s)),
      kTol));
}

TEST(PsmFk, HandComputedGeneralArmPose) {
  // q = (0.3, -0.2, 0.15, 0, 0.5, 0). Multiplying out R_03 with theta1 = q1 + pi/2 and
  // theta2 = q2 - pi/2 gives the shaft and the frame-3 x axis
  //   z3 = (sin q1 cos q2, -sin q2, -cos q1 cos q2),   x3 = (-sin q1 sin q2, -cos q2, cos q1 sin
  //   q2).
  // With q4 = 0: R_45 e_x = RotX(-pi/2) (cos th5, sin th5, 0) = (sin q5, 0, cos q5), so
  //   x5 = sin q5 x3 + cos q5 z3,   y5 = cos q5 x3 - sin q5 z3,
  // and with q6 = 0 the tip's z (jaw direction) is y6 = x5 and its x is -z6 = -y5:
  //   p_tip = L z3 + a6 x5.
  const double q1 = 0.3, q2 = -0.2, q3 = 0.15, q5 = 0.5;
  const Vec3 z3(std::sin(q1) * std::cos(q2), -std::sin(q2), -std::cos(q1) * std::cos(q2));
  const Vec3 x3(-std::sin(q1) * std::sin(q2), -std::cos(q2), std::cos(q1) * std::sin(q2));
  const Vec3 x5 = std::sin(q5) * x3 + std::cos(q5) * z3;
  const Vec3 y5 = std::cos(q5) * x3 - std::sin(q5) * z3;
  const double L = q3 + kShaftAtZero;
  const PsmFk fk = classic().fk(PsmJoints{q1, q2, q3, 0.0, q5, 0.0});
  EXPECT_TRUE(vectorsNear(fk.link(PsmLink::kRoll).translation(), L * z3, kTol));
  EXPECT_TRUE(vectorsNear(fk.link(PsmLink::kRoll).linear().col(2), z3, kTol));
  EXPECT_TRUE(vectorsNear(fk.T_base_tip().translation(), L * z3 + kA6 * x5, kTol));
  EXPECT_TRUE(vectorsNear(fk.T_base_tip().linear().col(2), x5, kTol));
  EXPECT_TRUE(vectorsNear(fk.T_base_tip().linear().col(0), -y5, kTol));
}

TEST(PsmFk, HandComputedWristYaw) {
  // q = (0, 0, 0.1, 0, 0, 0.4): the yaw does not move the tip origin; R_56 e_y =
  // RotX(-pi/2) (-sin th6, cos th6, 0) = (cos q6, 0, -sin q6), so with x5 = (0, 0, -1) and
  // z5 = (-1, 0, 0) (R_05 of the straight case) the jaw direction is
  //   z_tip = y6 = cos q6 x5 - sin q6 z5 = (sin q6, 0, -cos q6).
  const double q6 = 0.4;
  const PsmFk fk = classic().fk(PsmJoints{0.0, 0.0, 0.1, 0.0, 0.0, q6});
  EXPECT_TRUE(
      vectorsNear(fk.T_base_tip().translation(), Vec3(0, 0, -(0.1 + kShaftAtZero + kA6)), kTol));
  EXPECT_TRUE(
      vectorsNear(fk.T_base_tip().linear().col(2), Vec3(std::sin(q6), 0, -std::cos(q6)), kTol));
  // The yaw axis stays put: x_tip = -z6 = -y5 = (0, 1, 0) (column 2 of R_05 is y5 = (0, -1, 0)).
  EXPECT_TRUE(vectorsNear(fk.T_base_tip().linear().col(0), Vec3(0, 1, 0), kTol));
}

TEST(PsmFk, JawsOpenSymmetricallyAboutTheYawAxis) {
  // Straight case: R_tip = [0 1 0; 1 0 0; 0 0 -1]. jaw_1 = tip * RotX(-jaw/2): its tip point
  // (0, 0, l) becomes (0, l sin(jaw/2), l cos(jaw/2)) in the tip frame, i.e.
  // p_tip + (l sin(jaw/2), 0, -l cos(jaw/2)) in the base frame; jaw_2 mirrors it.
  const Psm psm = classic();
  const double jaw = 0.6;
  const double l = 0.0102;
  const PsmFk fk = psm.fk(PsmJoints{0.0, 0.0, 0.1, 0.0, 0.0, 0.0}, jaw);
  const Vec3 p_tip(0, 0, -(0.1 + kShaftAtZero + kA6));
  EXPECT_DOUBLE_EQ(fk.jaw, jaw);
  EXPECT_TRUE(vectorsNear(fk.p_jaw_1_tip_base,
                          p_tip + Vec3(l * std::sin(jaw / 2), 0, -l * std::cos(jaw / 2)), kTol));
  EXPECT_TRUE(vectorsNear(fk.p_jaw_2_tip_base,
                          p_tip + Vec3(-l * std::sin(jaw / 2), 0, -l * std::cos(jaw / 2)), kTol));
  EXPECT_TRUE(vectorsNear(fk.link(PsmLink::kJaw1).translation(), p_tip, kTol));
  // Both jaws share the opening axis with the tip frame.
  EXPECT_TRUE(
      vectorsNear(fk.link(PsmLink::kJaw1).linear().col(0), fk.T_base_tip().linear().col(0), kTol));
  EXPECT_TRUE(
      vectorsNear(fk.link(PsmLink::kJaw2).linear().col(0), fk.T_base_tip().linear().col(0), kTol));
  // jaw = 0: both jaws are the tip frame and the jaw tips are 10.2 mm along its z.
  const PsmFk closed = psm.fk(PsmJoints{0.0, 0.0, 0.1, 0.0, 0.0, 0.0}, 0.0);
  EXPECT_TRUE(posesNear(closed.link(PsmLink::kJaw1), closed.T_base_tip(), kTol));
  EXPECT_TRUE(vectorsNear(closed.p_jaw_2_tip_base, p_tip + Vec3(0, 0, -l), kTol));
}

TEST(PsmFk, LinkNamesRoundTrip) {
  const char* names[] = {"outer_yaw", "outer_pitch", "insertion", "roll", "wrist_pitch",
                         "wrist_yaw", "tip",         "jaw_1",     "jaw_2"};
  for (std::size_t i = 0; i < kPsmLinkCount; ++i) {
    EXPECT_EQ(psmLinkName(psmLinkAt(i)), names[i]);
    EXPECT_EQ(psmLinkFromName(names[i]), psmLinkAt(i));
  }
  EXPECT_FALSE(psmLinkFromName("elbow").has_value());
}

TEST(PsmFk, TipPoseAgreesWithFkAndChain) {
  const Psm psm = classic();
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const PsmJoints q = test::randomJoints(rng, psm);
    const PsmFk fk = psm.fk(q);
    EXPECT_TRUE(posesNear(psm.tipPose(q), fk.T_base_tip(), 1e-15));
    const ChainFk chain = forwardKinematics(psm.chain(), q);
    for (std::size_t j = 0; j < 6; ++j) {
      EXPECT_TRUE(posesNear(chain.T_base_link[j], fk.T_base_link[j], 1e-15));
    }
  }
}

TEST(PsmFk, TipJacobianMatchesFiniteDifferences) {
  for (const char* arm : {"PSM-Classic", "PSM-Si"}) {
    const Psm psm(builtinArm(arm), builtinTool(defaultToolFor(arm)));
    EXPECT_TRUE(sarpd::testing::checkJacobians(
        std::string("Psm::tipPose J_tip_q, ") + arm, [&](std::mt19937& rng) {
          const PsmJoints q = test::randomJoints(rng, psm, 0.0);
          Mat6 J;
          const Pose T = psm.tipPose(q, &J);
          sarpd::testing::JacobianCase c;
          c.analytic = J;
          c.tangent_map = [&psm, q, T](const Eigen::VectorXd& dq) -> Eigen::VectorXd {
            PsmJoints qd = q;
            for (std::size_t i = 0; i < 6; ++i)
              qd[i] += dq[static_cast<Eigen::Index>(i)];
            return geometry::se3Minus(psm.tipPose(qd), T);
          };
          c.description = "random joints within limits";
          return c;
        }));
  }
}

TEST(Psm, WrongJointCountThrows) {
  const Psm psm = classic();
  const std::array<double, 5> q{};
  EXPECT_THROW((void)psm.fk(q), Error);
}

TEST(Psm, MixingArmsAndToolsWithinReasonIsAllowed) {
  // Classic arm + Si tool: the pitch point is 0.467 - 0.4318 = 35 mm beyond the RCM at q3 = 0.
  const Psm mixed(builtinArm("PSM-Classic"), builtinTool("LND420006"));
  EXPECT_NEAR(mixed.shaftEnd(0.0), 0.0352, 1e-12);
  const Psm si_classic_tool(builtinArm("PSM-Si"), builtinTool("LND400006"));
  EXPECT_NEAR(si_classic_tool.shaftEnd(0.0), -0.0664, 1e-12);
}

TEST(Psm, RejectsAShaftThatCannotFit) {
  ArmDefinition arm = builtinArm("PSM-Classic");
  arm.joints[2].offset = -0.9;  // pitch point 0.48 m short of the RCM at q3 = 0
  try {
    (void)Psm(arm, builtinTool("LND400006"));
    FAIL() << "expected sarpd::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
}

TEST(Psm, RejectsAChainThatIsNotAPsm) {
  ToolDefinition tool = builtinTool("LND400006");
  tool.joints[1].alpha = 0.3;
  try {
    (void)Psm(builtinArm("PSM-Classic"), tool);
    FAIL() << "expected sarpd::Error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("LND400006"), std::string::npos) << m;
    EXPECT_NE(m.find("joint 5"), std::string::npos) << m;
    EXPECT_NE(m.find("alpha"), std::string::npos) << m;
  }
  ArmDefinition arm = builtinArm("PSM-Classic");
  arm.joints[2].type = JointType::kRevolute;
  EXPECT_THROW((void)Psm(arm, builtinTool("LND400006")), Error);
  arm = builtinArm("PSM-Classic");
  arm.joints[0].q_min = 2.0;  // above q_max
  EXPECT_THROW((void)Psm(arm, builtinTool("LND400006")), Error);
}

}  // namespace
}  // namespace sarpd::kinematics

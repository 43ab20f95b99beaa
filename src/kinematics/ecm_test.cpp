#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/dvrk_json.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/testing/files.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

namespace fs = std::filesystem;

Ecm classicEcm() {
  return Ecm(builtinEcm("ECM-Classic"));
}

EcmJoints randomEcmJoints(std::mt19937& rng, const Ecm& ecm) {
  EcmJoints q{};
  for (std::size_t i = 0; i < 4; ++i) {
    std::uniform_real_distribution<double> u(ecm.lowerLimits()[i], ecm.upperLimits()[i]);
    q[i] = u(rng);
  }
  return q;
}

TEST(EcmJson, TheShippedFileGivesTheBuiltinEcm) {
  const fs::path file = sarpd::shippedDataDir() / "dvrk-kinematics" / "ECM.json";
  const EcmDefinition read = readDvrkEcmJson(file);
  EXPECT_EQ(read.name, "ECM");
  EXPECT_EQ(read.source, file.string());
  const EcmDefinition builtin = builtinEcm("ECM-Classic");
  EXPECT_EQ(builtin.source, "built-in");
  EXPECT_EQ(read.joints, builtin.joints);
  EXPECT_EQ(read.joints[2].name, "insertion");
  EXPECT_EQ(read.joints[2].type, JointType::kPrismatic);
}

TEST(EcmJson, AFileWithoutFourJointsNamesTheList) {
  const fs::path dir = sarpd::testing::testDirectory();
  const std::string joint =
      R"({"alpha": 0.0, "A": 0.0, "theta": 0.0, "D": 0.0, "type": "revolute", "offset": 0.0})";
  const fs::path file = sarpd::testing::writeText(
      dir / "ECM.json", R"({"DH": {"convention": "modified", "links": [)" + joint + ", " + joint +
                            ", " + joint + "]}}");
  sarpd::testing::expectFileError([&] { (void)readDvrkEcmJson(file); }, file, "DH.links",
                                  "expected 4 joints (yaw, pitch, insertion, roll), got 3");
  fs::remove_all(dir);
}

TEST(Ecm, UnknownBuiltinNamesListTheValidOnes) {
  try {
    (void)builtinEcm("ECM-Si");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ECM-Si"), std::string::npos) << m;
    EXPECT_NE(m.find("ECM-Classic"), std::string::npos) << m;
  }
}

// Every link length is 0: the shaft passes through the RCM (the base origin) whatever the joints,
// the tip lies tipDistance(q3) along the tip frame's z, and the roll turns the view about it.
TEST(Ecm, TheShaftPassesThroughTheRcmAndTheRollTurnsTheViewAboutIt) {
  const Ecm ecm = classicEcm();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const EcmJoints q = randomEcmJoints(rng, ecm);
    const Pose T = ecm.tipPose(q);
    const Vec3 z = T.linear().col(2);
    EXPECT_LT((T.translation() - ecm.tipDistance(q[2]) * z).norm(), 1e-12) << "trial " << trial;
    EcmJoints rolled = q;
    rolled[3] = 0.5 * q[3];
    const Pose R = ecm.tipPose(rolled);
    EXPECT_LT((R.translation() - T.translation()).norm(), 1e-12);
    EXPECT_LT((R.linear().col(2) - z).norm(), 1e-12);
    const double turn = geometry::so3Log(R.linear().transpose() * T.linear()).z();
    EXPECT_NEAR(turn, 0.5 * q[3], 1e-12);
  }
  // dVRK's insertion offset and endoscope length: the tip is 0.7 mm past the RCM at q3 = 0.
  EXPECT_NEAR(ecm.tipDistance(0.0), 0.3829 - 0.3822, 1e-15);
  EXPECT_NEAR(ecm.tipDistance(0.1), 0.1007, 1e-15);
}

// The ECM's yaw, pitch and insertion are the PSM Classic's (the same DH), so its shaft points
// where a PSM's would at the same joints.
TEST(Ecm, ItsShaftPointsWhereThePsmsDoesAtTheSameJoints) {
  const Ecm ecm = classicEcm();
  const Psm psm(builtinArm("PSM-Classic"), builtinTool(defaultToolFor("PSM-Classic")));
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const EcmJoints q = randomEcmJoints(rng, ecm);
    const PsmJoints q_psm{q[0], q[1], 0.1, 0.0, 0.0, 0.0};
    const Vec3 z_psm = psm.fk(q_psm).T_base_link[2].linear().col(2);
    EXPECT_LT((ecm.tipPose(q).linear().col(2) - z_psm).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(Ecm, TipJacobianMatchesFiniteDifferences) {
  const Ecm ecm = classicEcm();
  EXPECT_TRUE(sarpd::testing::checkJacobians("Ecm::tipPose J_tip_q", [&](std::mt19937& rng) {
    const EcmJoints q = randomEcmJoints(rng, ecm);
    EcmTipJacobian J;
    const Pose T = ecm.tipPose(q, &J);
    sarpd::testing::JacobianCase c;
    c.analytic = J;
    c.tangent_map = [&ecm, q, T](const Eigen::VectorXd& dq) -> Eigen::VectorXd {
      EcmJoints qd = q;
      for (std::size_t i = 0; i < 4; ++i)
        qd[i] += dq[static_cast<Eigen::Index>(i)];
      return geometry::se3Minus(ecm.tipPose(qd), T);
    };
    c.description = "random joints within limits";
    return c;
  }));
}

TEST(Ecm, LimitsAndNanJoints) {
  const Ecm ecm = classicEcm();
  EXPECT_TRUE(ecm.withinLimits({0.0, 0.0, 0.1, 0.0}));
  EXPECT_FALSE(ecm.withinLimits({0.0, 0.0, -0.01, 0.0}));  // insertion below 0
  EXPECT_FALSE(ecm.withinLimits({0.0, 1.2, 0.1, 0.0}));    // pitch above 65 degrees
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ecm.withinLimits({0.0, nan, 0.1, 0.0}));
  EXPECT_FALSE(ecm.tipPose({0.0, nan, 0.1, 0.0}).matrix().allFinite());
}

// A chain that is not the ECM's is refused, naming the arm, its source and the joint.
TEST(Ecm, AWrongStructureNamesTheJoint) {
  const auto message = [](const EcmDefinition& d) {
    try {
      (void)Ecm(d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EcmDefinition d = builtinEcm("ECM-Classic");
  d.joints[2].type = JointType::kRevolute;
  std::string m = message(d);
  EXPECT_NE(m.find("ECM 'ECM-Classic' (built-in): joint 3 (insertion): expected a prismatic joint"),
            std::string::npos)
      << m;
  d = builtinEcm("ECM-Classic");
  d.joints[1].a = 0.01;
  m = message(d);
  EXPECT_NE(m.find("joint 2 (pitch): A = 0.01, expected 0"), std::string::npos) << m;
  d = builtinEcm("ECM-Classic");
  d.joints[0].alpha = 0.0;
  EXPECT_NE(message(d).find("joint 1 (yaw): alpha = 0"), std::string::npos) << message(d);
  d = builtinEcm("ECM-Classic");
  d.joints[3].q_min = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(d).find("joint 4 (roll): limits"), std::string::npos) << message(d);
  EXPECT_EQ(message(builtinEcm("ECM-Classic")), "");
}

}  // namespace
}  // namespace sarpd::kinematics

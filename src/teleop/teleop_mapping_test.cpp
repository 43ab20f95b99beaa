#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::teleop {
namespace {

using geometry::makePose;
using geometry::so3Exp;
using geometry::Vec3;

Mat3 Rz(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}
Mat3 Rx(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}

SlaveTarget startTarget() {
  return {0, makePose(Rx(M_PI) * Rz(0.3), Vec3(0.01, -0.02, -0.12)), 0.2};
}

MasterSample sample(TimeNs t, const Pose& T, double gripper = 0.0, bool clutch = false,
                    bool present = true) {
  return {t, T, gripper, clutch, present};
}

TeleopMappingOptions registeredOptions() {
  TeleopMappingOptions o;
  o.R_cam_display = Rx(0.4);
  o.R_base_cam = Rz(-1.1) * Rx(2.0);
  return o;
}

TEST(TeleopMapping, EngageDoesNotJump) {
  TeleopMapping m(registeredOptions(), startTarget());
  const Pose master = makePose(Rz(0.7) * Rx(-0.2), Vec3(0.3, 0.1, -0.2));
  EXPECT_EQ(m.update(sample(1, master)), MappingStatus::kEngaged);
  EXPECT_TRUE(m.target().T_base_tip.isApprox(startTarget().T_base_tip, 1e-12));
  EXPECT_EQ(m.update(sample(2, master)), MappingStatus::kFollowing);
  EXPECT_TRUE(m.target().T_base_tip.isApprox(startTarget().T_base_tip, 1e-12));
}

TEST(TeleopMapping, TranslationIsScaledAndRegistered) {
  const TeleopMappingOptions o = registeredOptions();
  TeleopMapping m(o, startTarget());
  const Pose master0 = makePose(Rz(0.7), Vec3(0.3, 0.1, -0.2));
  m.update(sample(1, master0));
  const Vec3 move_display(0.05, -0.02, 0.01);
  Pose master1 = master0;
  master1.translation() += move_display;
  m.update(sample(2, master1));
  // eq. 1 with R_base_display = R_base_cam R_cam_display: computed here from the options.
  const Vec3 expected = startTarget().T_base_tip.translation() +
                        0.2 * (o.R_base_cam * o.R_cam_display * move_display);
  EXPECT_LT((m.target().T_base_tip.translation() - expected).norm(), 1e-15);
  EXPECT_TRUE(m.target().T_base_tip.linear().isApprox(startTarget().T_base_tip.linear(), 1e-12));
}

TEST(TeleopMapping, RotationMirrorsTheMasterInTheBaseFrame) {
  const TeleopMappingOptions o = registeredOptions();
  TeleopMapping m(o, startTarget());
  const Pose master0 = makePose(Rz(0.7) * Rx(0.1), Vec3(0.3, 0.1, -0.2));
  m.update(sample(1, master0));
  // The operator turns the wrist by dR (display frame): the slave turns by the same rotation
  // expressed in its base frame, about its own tip.
  const Mat3 dR = so3Exp(Vec3(0.2, -0.1, 0.3));
  const Pose master1 = makePose(dR * master0.linear(), master0.translation());
  m.update(sample(2, master1));
  const Mat3 R_bd = o.R_base_cam * o.R_cam_display;
  const Mat3 expected = R_bd * dR * R_bd.transpose() * startTarget().T_base_tip.linear();
  EXPECT_LT((m.target().T_base_tip.linear() - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((m.target().T_base_tip.translation() - startTarget().T_base_tip.translation()).norm(),
            1e-15);
}

TEST(TeleopMapping, ClutchedMotionMovesNothingAndReleaseDoesNotJump) {
  TeleopMapping m(registeredOptions(), startTarget());
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.02);
  Pose master = makePose(Rz(0.2), Vec3(0.1, 0.0, 0.0));
  TimeNs t = 1;
  m.update(sample(t++, master));
  // Follow a while.
  for (int i = 0; i < 50; ++i) {
    master.translation() += Vec3(n(rng), n(rng), n(rng));
    master.linear() = so3Exp(Vec3(n(rng), n(rng), n(rng))) * master.linear();
    EXPECT_EQ(m.update(sample(t++, master)), MappingStatus::kFollowing);
  }
  const SlaveTarget before = m.target();
  // Clutch and move the master far away: the target holds.
  for (int i = 0; i < 50; ++i) {
    master.translation() += Vec3(0.01, -0.005, 0.002);
    master.linear() = so3Exp(Vec3(0.05, 0.02, -0.03)) * master.linear();
    EXPECT_EQ(m.update(sample(t++, master, 0.5, /*clutch=*/true)), MappingStatus::kClutched);
    EXPECT_TRUE(m.target().T_base_tip.isApprox(before.T_base_tip, 0.0));
    EXPECT_EQ(m.target().jaw, before.jaw);
  }
  // Release: no jump, then the motion resumes from here.
  EXPECT_EQ(m.update(sample(t++, master)), MappingStatus::kEngaged);
  EXPECT_TRUE(m.target().T_base_tip.isApprox(before.T_base_tip, 1e-12));
  master.translation() += Vec3(0.01, 0.0, 0.0);
  m.update(sample(t++, master));
  const double moved =
      (m.target().T_base_tip.translation() - before.T_base_tip.translation()).norm();
  EXPECT_NEAR(moved, 0.2 * 0.01, 1e-12);
}

TEST(TeleopMapping, OperatorAbsentHolds) {
  TeleopMapping m(registeredOptions(), startTarget());
  Pose master = makePose(Rz(0.2), Vec3(0.1, 0.0, 0.0));
  m.update(sample(1, master));
  master.translation() += Vec3(0.1, 0.1, 0.1);
  EXPECT_EQ(m.update(sample(2, master, 0.0, false, /*present=*/false)),
            MappingStatus::kOperatorAbsent);
  EXPECT_TRUE(m.target().T_base_tip.isApprox(startTarget().T_base_tip, 1e-12));
  EXPECT_FALSE(m.following());
  EXPECT_EQ(m.update(sample(3, master)), MappingStatus::kEngaged);
  EXPECT_TRUE(m.target().T_base_tip.isApprox(startTarget().T_base_tip, 1e-12));
}

TEST(TeleopMapping, GripperMapsToJawWithinLimits) {
  TeleopMappingOptions o;
  o.gripper_to_jaw_scale = 1.5;
  o.gripper_to_jaw_offset = -0.1;
  o.jaw_min = -0.3;
  o.jaw_max = 1.2;
  TeleopMapping m(o, startTarget());
  const Pose master = Pose::Identity();
  m.update(sample(1, master, 0.4));
  EXPECT_NEAR(m.target().jaw, 1.5 * 0.4 - 0.1, 1e-15);
  m.update(sample(2, master, 5.0));
  EXPECT_EQ(m.target().jaw, 1.2);
  m.update(sample(3, master, -5.0));
  EXPECT_EQ(m.target().jaw, -0.3);
}

TEST(TeleopMapping, RejectsBadSamplesAndNeverEmitsNan) {
  TeleopMapping m(registeredOptions(), startTarget());
  const Pose master = makePose(Rz(0.2), Vec3(0.1, 0.0, 0.0));
  m.update(sample(10, master));
  const SlaveTarget held = m.target();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  Pose bad = master;
  bad.translation().y() = nan;
  EXPECT_EQ(m.update(sample(11, bad)), MappingStatus::kRejectedNonFinite);
  bad = master;
  bad.linear()(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.update(sample(12, bad)), MappingStatus::kRejectedNonFinite);
  EXPECT_EQ(m.update(sample(13, master, nan)), MappingStatus::kRejectedNonFinite);
  bad = master;
  bad.linear() *= 1.01;  // a non-unit quaternion turned into a matrix looks like this
  EXPECT_EQ(m.update(sample(14, bad)), MappingStatus::kRejectedNotRotation);
  EXPECT_EQ(m.update(sample(10, master)), MappingStatus::kRejectedStampNotMonotonic);
  EXPECT_EQ(m.update(sample(9, master)), MappingStatus::kRejectedStampNotMonotonic);
  EXPECT_TRUE(m.target().T_base_tip.matrix().allFinite());
  EXPECT_TRUE(m.target().T_base_tip.isApprox(held.T_base_tip, 0.0));
  EXPECT_TRUE(isRejected(MappingStatus::kRejectedNotRotation));
  EXPECT_FALSE(isRejected(MappingStatus::kClutched));
  // A good sample after the bad ones is taken.
  EXPECT_EQ(m.update(sample(15, master)), MappingStatus::kFollowing);
}

TEST(TeleopMapping, ValidateNamesTheField) {
  auto expectField = [](const TeleopMappingOptions& o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("TeleopMappingOptions." + field), std::string::npos)
          << e.what();
    }
  };
  TeleopMappingOptions o;
  o.scale = -1.0;
  expectField(o, "scale");
  o = {};
  o.R_cam_display = 2.0 * Mat3::Identity();
  expectField(o, "R_cam_display");
  o = {};
  o.R_base_cam(0, 0) = std::numeric_limits<double>::quiet_NaN();
  expectField(o, "R_base_cam");
  o = {};
  o.jaw_min = 2.0;
  expectField(o, "jaw_min");
  EXPECT_THROW(TeleopMapping(o, startTarget()), Error);
}

TEST(TeleopMapping, NewHandEyeReengagesWithoutJump) {
  TeleopMapping m(registeredOptions(), startTarget());
  Pose master = makePose(Rz(0.2), Vec3(0.1, 0.0, 0.0));
  m.update(sample(1, master));
  master.translation() += Vec3(0.02, 0.0, 0.0);
  m.update(sample(2, master));
  const SlaveTarget before = m.target();
  const Mat3 new_R_base_cam = Rz(0.5);
  m.setBaseCameraRotation(new_R_base_cam);
  m.update(sample(3, master));
  EXPECT_TRUE(m.target().T_base_tip.isApprox(before.T_base_tip, 1e-12));
  master.translation() += Vec3(0.01, 0.0, 0.0);
  m.update(sample(4, master));
  const Vec3 step = m.target().T_base_tip.translation() - before.T_base_tip.translation();
  const Vec3 expected = 0.2 * (new_R_base_cam * Rx(0.4) * Vec3(0.01, 0.0, 0.0));
  EXPECT_LT((step - expected).norm(), 1e-15);
}

}  // namespace
}  // namespace sarpd::teleop

// The master-slave loop of paper Fig. 2 in lock-step: mapping -> delay -> simulated slave, and the
// predictor beside it. With a constant delay and a perfect slave, the slave executes at step
// n + n_d/2 exactly what the predictor showed at step n (paper eq. 3).

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/simulated_psm.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

#include "test_psm.hpp"

namespace sarpd::teleop {
namespace {

using geometry::Vec3;

struct SlaveFeedback {
  kinematics::PsmJoints q;
};

// A smooth master motion in the display frame with the clutch pressed for a while in the middle.
MasterSample masterAt(int n, TimeNs t) {
  const double s = 1e-3 * n;
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.05 * std::sin(0.9 * s), 0.04 * std::sin(1.3 * s + 0.2),
                         0.03 * (1.0 - std::cos(0.7 * s)));
  T.linear() = geometry::so3Exp(Vec3(0.3 * std::sin(0.8 * s), 0.2 * std::sin(0.5 * s), 0.1 * s));
  MasterSample m;
  m.stamp = t;
  m.T_display_master = T;
  m.gripper = 0.3 + 0.2 * std::sin(2.0 * s);
  m.clutch_pressed = n >= 1200 && n < 1500;
  return m;
}

TEST(TeleopLoop, LockStepConstantDelayPerfectSlave) {
  const kinematics::Psm psm = test::classicLnd();
  const TimeNs dt = 1'000'000;  // 1 kHz
  const double one_way_s = 0.5;
  const int n_half = 500;  // n_d / 2 steps
  SimulatedClock clock(0);

  TeleopMappingOptions mo;
  mo.R_cam_display = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  mo.R_base_cam = Eigen::AngleAxisd(2.5, Vec3(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const Pose T0 = psm.tipPose(test::homeJoints());
  TeleopMapping mapping(mo, {0, T0, 0.0});
  Predictor predictor(psm, {}, test::homeJoints(), 0.0);
  SimulatedPsm slave(psm, {}, test::homeJoints(), 0.0);

  DelayChannelOptions co;
  co.delay_s = one_way_s;
  DelayChannel<SlaveTarget> commands(co);
  DelayChannel<SlaveFeedback> feedback(co);

  const int steps = 3000;
  std::map<int, Prediction> predicted;  // by master step
  std::map<int, SlaveTarget> targets;
  std::map<int, kinematics::PsmJoints> slave_joints;  // by slave step
  int feedback_checked = 0;
  for (int n = 0; n < steps; ++n) {
    const TimeNs now = clock.now();
    // Master side.
    const MappingStatus ms = mapping.update(masterAt(n, now));
    ASSERT_FALSE(isRejected(ms));
    const SlaveTarget target = mapping.target();
    if (ms == MappingStatus::kClutched) {
      ASSERT_TRUE(target.T_base_tip.isApprox(targets.at(n - 1).T_base_tip, 0.0));
    }
    targets[n] = target;
    predicted[n] = predictor.update(SlaveTarget{now, target.T_base_tip, target.jaw});
    ASSERT_EQ(commands.send(SlaveTarget{now, target.T_base_tip, target.jaw}, now, now),
              SendStatus::kQueued);
    for (const auto& e : feedback.receive(now)) {
      // The console receives the slave's joints measured exactly n_d/2 steps earlier.
      const int k = static_cast<int>(e.sender_stamp / dt);
      ASSERT_EQ(k, n - n_half);
      ASSERT_EQ(e.payload.q, slave_joints.at(k));
      ++feedback_checked;
    }
    // Slave side.
    for (const auto& e : commands.receive(now)) {
      const int m = static_cast<int>(e.sender_stamp / dt);
      ASSERT_EQ(m, n - n_half);
      slave.servo(e.payload);
    }
    slave.step(1e-3);
    slave_joints[n] = slave.measuredJoints();
    ASSERT_EQ(feedback.send(SlaveFeedback{slave.measuredJoints()}, now, now), SendStatus::kQueued);
    clock.advance(dt);
  }
  EXPECT_EQ(feedback_checked, steps - n_half);

  // s[n] = s_m[n - n_d/2] and prediction(n) = slave(n + n_d/2), to 1e-9.
  int compared = 0;
  for (int n = 0; n + n_half < steps; ++n) {
    const kinematics::PsmJoints& q_slave = slave_joints.at(n + n_half);
    const Prediction& p = predicted.at(n);
    for (std::size_t i = 0; i < 6; ++i)
      ASSERT_NEAR(p.q[i], q_slave[i], 1e-9) << "n " << n;
    const geometry::PoseDistance d =
        geometry::poseDistance(psm.tipPose(q_slave), targets.at(n).T_base_tip);
    ASSERT_LT(d.translation, 1e-9) << "n " << n;
    ASSERT_LT(d.rotation, 1e-9) << "n " << n;
    ++compared;
  }
  EXPECT_EQ(compared, steps - n_half);
  // Before any command arrived the slave held its initial joints.
  for (int n = 0; n < n_half; ++n)
    ASSERT_EQ(slave_joints.at(n), test::homeJoints());
}

TEST(TeleopLoop, OpacityComparesTheTargetWithTheShownSlavePose) {
  // eq. 7: l is measured against the pose that came with the image on screen.
  const kinematics::Psm psm = test::classicLnd();
  const Pose T_shown = psm.tipPose(test::homeJoints());
  Pose T_target = T_shown;
  T_target.translation() += Vec3(0.0, 0.0093, 0.0);
  EXPECT_NEAR(opacity(T_target.translation(), T_shown.translation()), 0.4, 1e-12);
}

}  // namespace
}  // namespace sarpd::teleop

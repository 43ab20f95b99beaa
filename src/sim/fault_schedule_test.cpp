// The fault schedule (fault_schedule.hpp): the storm's content and validity, the console-time
// moments its faults settle at, what RobotFaults does to frames and FaultyCommands to commands.

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include <sarpd/sim/fault_schedule.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::sim {
namespace {

TEST(FaultSchedule, TheStormHasEveryFaultOfTheIssueOneAtATime) {
  const FaultSchedule storm = stormSchedule("PSM2");
  EXPECT_NO_THROW(storm.validate());
  EXPECT_EQ(storm.name, "storm");
  EXPECT_FALSE(storm.empty());
  // Jitter up to 200 ms, 10 % loss and reordering both ways, a 3 s outage each way.
  for (const auto* link : {&storm.to_robot, &storm.to_console}) {
    ASSERT_EQ(link->size(), 2U);
    EXPECT_DOUBLE_EQ((*link)[0].jitter_s, 0.2);
    EXPECT_DOUBLE_EQ((*link)[0].loss_probability, 0.1);
    EXPECT_TRUE((*link)[0].allow_reordering);
    EXPECT_TRUE((*link)[1].outage);
    EXPECT_DOUBLE_EQ((*link)[1].end_s - (*link)[1].start_s, 3.0);
  }
  ASSERT_EQ(storm.camera.size(), 3U);
  EXPECT_EQ(storm.camera[0].kind, CameraFaultKind::kBlack);
  EXPECT_EQ(storm.camera[1].kind, CameraFaultKind::kFrozen);
  EXPECT_EQ(storm.camera[2].kind, CameraFaultKind::kDropped);
  EXPECT_EQ(storm.joint_nan.size(), 1U);
  EXPECT_EQ(storm.master_nan.size(), 1U);
  ASSERT_EQ(storm.occlusions.size(), 1U);
  EXPECT_EQ(storm.occlusions[0].arm, "PSM2");
  EXPECT_DOUBLE_EQ(storm.lastEnd(), 27.0);

  // At d = 1 s each fault reaches the console at least 1 s after the one before has settled:
  // each recovery is timed alone.
  const std::vector<FaultEvent> events = faultEvents(storm, 0.5);
  ASSERT_EQ(events.size(), 10U);
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_GE(events[i].settles_at_s, events[i - 1].settles_at_s) << events[i].kind;
    if (i == 1) {  // the bad link is one fault both ways at once
      EXPECT_EQ(events[0].kind, "jitter/loss/reordering to robot");
      EXPECT_EQ(events[1].kind, "jitter/loss/reordering to console");
      continue;
    }
    // The next fault's first effect on the console comes after this one settled.
    const bool console_side = events[i].kind.find("to robot") != std::string::npos ||
                              events[i].kind.find("master") != std::string::npos;
    const double first_effect = events[i].start_s + (console_side ? 0.0 : 0.5);
    EXPECT_GE(first_effect, events[i - 1].settles_at_s + 1.0) << events[i].kind;
  }
}

// A frozen camera is only a fault while something moves: a still scene's images are rightly the
// same, and the console cannot (and need not) tell them from a frozen capture. So the storm's
// frozen window must find the demo's surgeon (seed 1) moving: at d = 1 s the robot runs half a
// delay behind the master, and each frame of the window must show a tool away from where it was in
// the last good frame before the window.
TEST(FaultSchedule, TheStormsFrozenWindowFindsTheDemosSurgeonMoving) {
  const FaultSchedule storm = stormSchedule("PSM2");
  const auto frozen =
      std::find_if(storm.camera.begin(), storm.camera.end(),
                   [](const CameraFault& f) { return f.kind == CameraFaultKind::kFrozen; });
  ASSERT_NE(frozen, storm.camera.end());
  PegTransferOperatorOptions options;
  options.seed = 1;
  const PegTransferOperator op(defaultPegTransferSetup(), options);
  constexpr double kHalfDelayS = 0.5;
  constexpr double kFramePeriodS = 1.0 / 30.0;
  const auto tipAt = [&](PegArm arm, double robot_s) -> Vec3 {
    return op.plannedTool(arm, teleop::secondsToNs(robot_s - kHalfDelayS)).T_cam_tip.translation();
  };
  const double last_good_s = frozen->window.start_s - kFramePeriodS;
  const std::array<Vec3, 2> last_good = {tipAt(PegArm::kA, last_good_s),
                                         tipAt(PegArm::kB, last_good_s)};
  for (double t = frozen->window.start_s; t < frozen->window.end_s; t += kFramePeriodS) {
    const double moved_m = std::max((tipAt(PegArm::kA, t) - last_good[0]).norm(),
                                    (tipAt(PegArm::kB, t) - last_good[1]).norm());
    EXPECT_GT(moved_m, 1e-4) << "robot time " << t << " s";
  }
}

TEST(FaultSchedule, EventsSettleAtTheEndOnTheConsolesSideAndHalfADelayLaterOnTheRobots) {
  FaultSchedule s;
  s.to_robot.push_back({.start_s = 1.0, .end_s = 2.0, .outage = true});
  s.to_console.push_back({.start_s = 3.0, .end_s = 4.0, .outage = true});
  s.camera.push_back({{5.0, 5.5}, CameraFaultKind::kBlack});
  s.master_nan.push_back({6.0, 6.1});
  const std::vector<FaultEvent> events = faultEvents(s, 0.25);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, "outage to robot");
  EXPECT_DOUBLE_EQ(events[0].settles_at_s, 2.0);
  EXPECT_EQ(events[1].kind, "outage to console");
  EXPECT_DOUBLE_EQ(events[1].settles_at_s, 4.25);
  EXPECT_EQ(events[2].kind, "black frames");
  EXPECT_DOUBLE_EQ(events[2].settles_at_s, 5.75);
  EXPECT_EQ(events[3].kind, "NaN commands from master");
  EXPECT_DOUBLE_EQ(events[3].settles_at_s, 6.1);
}

TEST(FaultSchedule, ValidateNamesTheListAndTheField) {
  using testing::errorOf;
  FaultSchedule s;
  s.camera.push_back({{2.0, 1.0}, CameraFaultKind::kBlack});
  EXPECT_NE(errorOf([&] { s.validate(); }).find("FaultSchedule.camera[0].end_s"),
            std::string::npos);
  s.camera = {{{1.0, 2.0}, CameraFaultKind::kBlack}, {{1.5, 3.0}, CameraFaultKind::kFrozen}};
  EXPECT_NE(errorOf([&] { s.validate(); }).find("FaultSchedule.camera[1].start_s"),
            std::string::npos);
  s.camera.clear();
  s.joint_nan.push_back({std::nan(""), 1.0});
  EXPECT_NE(errorOf([&] { s.validate(); }).find("FaultSchedule.joint_nan[0].start_s"),
            std::string::npos);
  s.joint_nan.clear();
  s.to_console.push_back({.start_s = 1.0, .end_s = 2.0, .loss_probability = 1.5});
  const std::string link = errorOf([&] { s.validate(); });
  EXPECT_NE(link.find("FaultSchedule.to_console"), std::string::npos) << link;
  EXPECT_NE(link.find("loss_probability"), std::string::npos) << link;
}

TEST(FaultSchedule, ByNameKnowsNoneAndStorm) {
  EXPECT_TRUE(scheduleByName("none").empty());
  EXPECT_EQ(scheduleByName("storm").name, "storm");
  const std::string error = testing::errorOf([] { (void)scheduleByName("hail"); });
  EXPECT_NE(error.find("'hail'"), std::string::npos);
  EXPECT_NE(error.find("none, storm"), std::string::npos);
}

RobotFrame frameAt(double t_s, int value) {
  RobotFrame f;
  f.stamp = teleop::secondsToNs(t_s);
  f.left = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(value));
  f.right = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(value + 1));
  f.q = {kinematics::PsmJoints{0.1, 0.2, 0.15, 0.0, 0.1, -0.1}};
  f.jaw = {0.2};
  return f;
}

TEST(RobotFaults, FrozenRepeatsTheLastGoodImagesBlackZeroesDroppedSendsNothing) {
  FaultSchedule s;
  s.camera = {{{1.0, 2.0}, CameraFaultKind::kFrozen},
              {{3.0, 4.0}, CameraFaultKind::kBlack},
              {{5.0, 6.0}, CameraFaultKind::kDropped}};
  RobotFaults faults(s);
  const RobotFrame good = frameAt(0.9, 50);
  const std::optional<RobotFrame> out_good = faults.apply(good);
  ASSERT_TRUE(out_good);
  EXPECT_EQ(out_good->left.data, good.left.data);  // untouched

  const RobotFrame during = frameAt(1.5, 90);
  const std::optional<RobotFrame> frozen = faults.apply(during);
  ASSERT_TRUE(frozen);
  EXPECT_EQ(frozen->left.data, good.left.data);  // the last good images again...
  EXPECT_EQ(frozen->right.data, good.right.data);
  EXPECT_EQ(frozen->stamp, during.stamp);             // ...under the new stamp and joints
  EXPECT_EQ(during.left.at<cv::Vec3b>(0, 0)[0], 90);  // the frame's own images not written

  const RobotFrame dark = frameAt(3.5, 120);
  const std::optional<RobotFrame> black = faults.apply(dark);
  ASSERT_TRUE(black);
  EXPECT_EQ(cv::countNonZero(black->left.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(black->right.reshape(1)), 0);
  EXPECT_EQ(dark.left.at<cv::Vec3b>(0, 0)[0], 120);

  EXPECT_FALSE(faults.apply(frameAt(5.0, 10)).has_value());
  EXPECT_TRUE(faults.apply(frameAt(6.0, 10)).has_value());  // windows are half-open
}

TEST(RobotFaults, ANanBurstMakesEveryJointAndJawNaNInItsWindowOnly) {
  FaultSchedule s;
  s.joint_nan = {{1.0, 1.2}};
  RobotFaults faults(s);
  const std::optional<RobotFrame> before = faults.apply(frameAt(0.99, 50));
  ASSERT_TRUE(before);
  EXPECT_TRUE(std::isfinite(before->q[0][0]));
  const std::optional<RobotFrame> burst = faults.apply(frameAt(1.1, 50));
  ASSERT_TRUE(burst);
  for (const double v : burst->q[0])
    EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(std::isnan(burst->jaw[0]));
  EXPECT_TRUE(std::isfinite(faults.apply(frameAt(1.2, 50))->jaw[0]));
}

class FixedCommands final : public CommandSource {
 public:
  ConsoleCommand at(TimeNs t) override {
    ConsoleCommand c;
    c.stamp = t;
    c.targets = {{t, Pose::Identity(), 0.3}, {t, Pose::Identity(), 0.4}};
    return c;
  }
};

TEST(FaultyCommands, TargetsAreNaNInTheWindowsAndCountedByNonFiniteValues) {
  FaultyCommands commands(std::make_unique<FixedCommands>(), {{1.0, 1.5}});
  const ConsoleCommand before = commands.at(teleop::secondsToNs(0.5));
  EXPECT_EQ(nonFiniteValues(before.targets), 0U);
  const ConsoleCommand during = commands.at(teleop::secondsToNs(1.2));
  EXPECT_EQ(nonFiniteValues(during.targets), 2U * (16U + 1U));   // 4x4 pose and jaw per arm
  EXPECT_EQ(during.targets[0].stamp, teleop::secondsToNs(1.2));  // stamps stay
  EXPECT_EQ(nonFiniteValues(commands.at(teleop::secondsToNs(1.5)).targets), 0U);
  EXPECT_THROW(FaultyCommands(nullptr, {}), Error);
}

}  // namespace
}  // namespace sarpd::sim

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>

namespace sarpd::ros1 {
namespace {

TEST(Conversions, PoseRoundTripsAndBadOnesAreRefused) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.01, -0.02, 0.15);
  const PoseStampedMsg msg = toPoseStamped(T, 1'500'000'123, "PSM1_base");
  EXPECT_EQ(toNs(msg.header.stamp), 1'500'000'123);
  EXPECT_EQ(msg.header.frame_id, "PSM1_base");
  const Checked<Pose> back = fromPose(msg.pose);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back.value->isApprox(T, 1e-12));

  PoseMsg nan = msg.pose;
  nan.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fromPose(nan));
  EXPECT_NE(fromPose(nan).problem.find("position"), std::string::npos);
  PoseMsg scaled = msg.pose;
  scaled.orientation.w *= 2.0;
  EXPECT_FALSE(fromPose(scaled));
  EXPECT_NE(fromPose(scaled).problem.find("unit quaternion"), std::string::npos);
}

TEST(Conversions, JointStatesAreCheckedForLengthAndFiniteness) {
  const kinematics::PsmJoints q{0.1, -0.2, 0.12, 0.3, -0.4, 0.5};
  const JointStateMsg msg = toJointState(q, 42);
  const auto back = fromPsmJointState(msg);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back.value, q);
  JointStateMsg short_msg = msg;
  short_msg.position.pop_back();
  EXPECT_NE(fromPsmJointState(short_msg).problem.find("5 joint positions"), std::string::npos);
  JointStateMsg nan = msg;
  nan.position[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(fromPsmJointState(nan).problem.find("joint 4"), std::string::npos);
  EXPECT_DOUBLE_EQ(*fromSingleJointState(toSingleJointState(0.7, 1, "jaw")).value, 0.7);
  JointStateMsg two = toSingleJointState(0.7, 1, "jaw");
  two.position.push_back(0.1);
  EXPECT_FALSE(fromSingleJointState(two));
}

TEST(Conversions, JointNamesOfDvrk22And23AreBothTakenByName) {
  const kinematics::PsmJoints q{0.1, -0.2, 0.15, 0.3, 0.2, -0.1};
  JointStateMsg msg = toJointState(q, 42);
  ASSERT_EQ(msg.name.size(), 6U);
  EXPECT_EQ(toStdString(msg.name[0]), "yaw");  // sarpd_sim publishes the current names
  // dVRK 2.2's names, in another order: taken by name.
  JointStateMsg old;
  const std::vector<std::pair<const char*, double>> shuffled = {
      {"outer_roll", q[3]},      {"outer_yaw", q[0]},   {"outer_wrist_yaw", q[5]},
      {"outer_insertion", q[2]}, {"outer_pitch", q[1]}, {"outer_wrist_pitch", q[4]}};
  for (const auto& [name, value] : shuffled) {
    old.name.push_back(name);
    old.position.push_back(value);
  }
  EXPECT_EQ(*fromPsmJointState(old).value, q);
  // No names: the order given.
  JointStateMsg plain = msg;
  plain.name.clear();
  EXPECT_EQ(*fromPsmJointState(plain).value, q);
  // Names of something else: refused, and the message says which names it knows.
  JointStateMsg other = msg;
  other.name[2] = "elbow";
  EXPECT_NE(fromPsmJointState(other).problem.find("elbow"), std::string::npos);
}

TEST(Conversions, TheOperatingStateIsDvrksWords) {
  const console::ArmState enabled{.state = console::OperatingState::kEnabled, .homed = true};
  const console::ArmState back = fromOperatingState(toOperatingState(enabled, 3));
  EXPECT_EQ(back.state, console::OperatingState::kEnabled);
  EXPECT_TRUE(back.ready());
  OperatingStateMsg msg = toOperatingState(enabled, 3);
  EXPECT_EQ(toStdString(msg.state), "ENABLED");
  msg.is_homed = false;
  EXPECT_FALSE(fromOperatingState(msg).ready());
  for (const auto& [word, state] : {std::pair{"DISABLED", console::OperatingState::kDisabled},
                                    std::pair{"PAUSED", console::OperatingState::kPaused},
                                    std::pair{"FAULT", console::OperatingState::kFault},
                                    std::pair{"UNDEFINED", console::OperatingState::kUnknown}}) {
    msg.state = rosString(word);
    msg.is_homed = true;
    EXPECT_EQ(fromOperatingState(msg).state, state) << word;
    EXPECT_FALSE(fromOperatingState(msg).ready()) << word;
  }
}

TEST(Conversions, ImagesAreCheckedBeforeAByteIsRead) {
  cv::Mat bgr(3, 5, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const ImageMsg msg = toImage(bgr, 7, "left");
  EXPECT_EQ(msg.encoding, "bgr8");
  const auto back = fromImage(msg, 5, 3);
  ASSERT_TRUE(back);
  EXPECT_EQ(cv::norm(*back.value, bgr, cv::NORM_INF), 0.0);

  ImageMsg rgb = msg;
  rgb.encoding = "rgb8";
  const auto swapped = fromImage(rgb, 5, 3);
  ASSERT_TRUE(swapped);
  EXPECT_EQ(swapped.value->at<cv::Vec3b>(1, 2)[0], bgr.at<cv::Vec3b>(1, 2)[2]);

  EXPECT_NE(fromImage(msg, 6, 3).problem.find("5 x 3 pixels"), std::string::npos);
  ImageMsg depth = msg;
  depth.encoding = "16UC1";
  EXPECT_NE(fromImage(depth, 5, 3).problem.find("16UC1"), std::string::npos);
  // A grey camera's mono8 image stays grey, both ways.
  cv::Mat grey(3, 5, CV_8UC1);
  cv::randu(grey, 0, 255);
  const ImageMsg mono = toImage(grey, 7, "left");
  EXPECT_EQ(mono.encoding, "mono8");
  EXPECT_EQ(mono.step, 5U);
  const auto grey_back = fromImage(mono, 5, 3);
  ASSERT_TRUE(grey_back);
  EXPECT_EQ(grey_back.value->type(), CV_8UC1);
  EXPECT_EQ(cv::norm(*grey_back.value, grey, cv::NORM_INF), 0.0);
  ImageMsg short_mono = mono;
  short_mono.data.resize(short_mono.data.size() - 1);
  EXPECT_NE(fromImage(short_mono, 5, 3).problem.find("bytes of data"), std::string::npos);
  EXPECT_THROW((void)toImage(cv::Mat(3, 5, CV_16UC1), 7, "left"), Error);
  ImageMsg truncated = msg;
  truncated.data.resize(truncated.data.size() - 1);
  EXPECT_NE(fromImage(truncated, 5, 3).problem.find("bytes of data"), std::string::npos);
  ImageMsg narrow = msg;
  narrow.step = 14;
  EXPECT_NE(fromImage(narrow, 5, 3).problem.find("step"), std::string::npos);
}

TEST(Conversions, ThePedalIsButtonZeroAndAClickIsReleasedAlready) {
  EXPECT_EQ(*fromPedal(toPedal(Pedal::kPressed, 1)).value, Pedal::kPressed);
  EXPECT_EQ(*fromPedal(toPedal(Pedal::kReleased, 1)).value, Pedal::kReleased);
  // dVRK's console sends 2 for a quick tap: the pedal is up again, not stuck down.
  JoyMsg click;
  click.buttons = {2};
  EXPECT_EQ(*fromPedal(click).value, Pedal::kClicked);
  EXPECT_FALSE(isDown(Pedal::kClicked));
  EXPECT_TRUE(isDown(Pedal::kPressed));
  EXPECT_FALSE(isDown(Pedal::kReleased));
  JoyMsg odd;
  odd.buttons = {7};
  EXPECT_NE(fromPedal(odd).problem.find("buttons[0] is 7"), std::string::npos);
  EXPECT_FALSE(fromPedal(JoyMsg{}));
}

}  // namespace
}  // namespace sarpd::ros1

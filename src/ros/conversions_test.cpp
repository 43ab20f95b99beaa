#include <cmath>
#include <limits>

#include <gtest/gtest.h>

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
  ImageMsg mono = msg;
  mono.encoding = "mono8";
  EXPECT_NE(fromImage(mono, 5, 3).problem.find("mono8"), std::string::npos);
  ImageMsg truncated = msg;
  truncated.data.resize(truncated.data.size() - 1);
  EXPECT_NE(fromImage(truncated, 5, 3).problem.find("bytes of data"), std::string::npos);
  ImageMsg narrow = msg;
  narrow.step = 14;
  EXPECT_NE(fromImage(narrow, 5, 3).problem.find("step"), std::string::npos);
}

TEST(Conversions, ThePedalIsButtonZero) {
  EXPECT_TRUE(*fromPedal(toPedal(true, 1)).value);
  EXPECT_FALSE(*fromPedal(toPedal(false, 1)).value);
  EXPECT_FALSE(fromPedal(JoyMsg{}));
}

}  // namespace
}  // namespace sarpd::ros1

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/frame_assembler.hpp>

namespace sarpd::ros1 {
namespace {

constexpr TimeNs kMs = 1'000'000;

cv::Mat image(int value) {
  return cv::Mat(4, 6, CV_8UC3, cv::Scalar(value, value, value));
}

kinematics::PsmJoints joints(double v) {
  return {v, v, 0.1, v, v, v};
}

TEST(FrameAssembler, PutsTogetherWhatCameWithTheSameStampInAnyOrder) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 2});
  assembler.addJaw(1, 100 * kMs, 0.3);
  assembler.addRight(100 * kMs, image(2));
  assembler.addJoints(0, 100 * kMs, joints(0.1));
  EXPECT_FALSE(assembler.take().frame);  // left, arm 1's joints and arm 0's jaw missing
  assembler.addLeft(100 * kMs, image(1));
  assembler.addJoints(1, 100 * kMs, joints(0.2));
  EXPECT_FALSE(assembler.take().frame);
  assembler.addJaw(0, 100 * kMs, 0.4);
  const FrameAssembler::Taken taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_TRUE(taken.problem.empty());
  EXPECT_EQ(taken.frame->stamp, 100 * kMs);
  EXPECT_EQ(taken.frame->left.at<cv::Vec3b>(0, 0)[0], 1);
  EXPECT_EQ(taken.frame->right.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_DOUBLE_EQ(taken.frame->q[1][0], 0.2);
  EXPECT_DOUBLE_EQ(taken.frame->jaw[0], 0.4);
  EXPECT_DOUBLE_EQ(taken.frame->jaw[1], 0.3);
  EXPECT_FALSE(assembler.take().frame);  // taken once
}

// setpoint_js is optional: a frame carries the setpoints when every arm's came with it, and is
// never held back or dropped without them.
TEST(FrameAssembler, CarriesTheSetpointsWhenEveryArmHasThem) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 2});
  const auto pair = [&](TimeNs t) {
    assembler.addLeft(t, image(1));
    assembler.addRight(t, image(2));
    for (std::size_t a = 0; a < 2; ++a) {
      assembler.addJoints(a, t, joints(0.1 * static_cast<double>(a + 1)));
      assembler.addJaw(a, t, 0.0);
    }
  };
  pair(100 * kMs);
  assembler.addSetpoint(0, 100 * kMs, joints(0.15));  // arm 1's setpoint missing
  auto taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_TRUE(taken.frame->q_setpoint.empty());
  pair(133 * kMs);
  assembler.addSetpoint(0, 133 * kMs, joints(0.15));
  assembler.addSetpoint(1, 133 * kMs, joints(0.25));
  taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  ASSERT_EQ(taken.frame->q_setpoint.size(), 2U);
  EXPECT_DOUBLE_EQ(taken.frame->q_setpoint[0][0], 0.15);
  EXPECT_DOUBLE_EQ(taken.frame->q_setpoint[1][0], 0.25);
  EXPECT_DOUBLE_EQ(taken.frame->q[1][0], 0.2);  // the measured joints beside them
  // Setpoints too far from the frame's stamp are left out, not a reason to drop it.
  pair(300 * kMs);
  assembler.addSetpoint(0, 200 * kMs, joints(0.15));
  assembler.addSetpoint(1, 200 * kMs, joints(0.25));
  taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_TRUE(taken.problem.empty());
  EXPECT_TRUE(taken.frame->q_setpoint.empty());
  EXPECT_THROW(assembler.addSetpoint(2, 300 * kMs, joints(0.0)), Error);
}

TEST(FrameAssembler, TakesTheNearestJointsOnceALaterSampleHasCome) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1, .joint_tolerance_s = 0.02});
  assembler.addLeft(100 * kMs, image(1));
  assembler.addRight(101 * kMs, image(2));  // another grabber: 1 ms apart
  assembler.addJoints(0, 92 * kMs, joints(0.92));
  assembler.addJaw(0, 92 * kMs, 0.0);
  EXPECT_FALSE(assembler.take().frame);  // a sample nearer than 8 ms may still come
  assembler.addJoints(0, 102 * kMs, joints(1.02));
  assembler.addJaw(0, 102 * kMs, 0.5);
  const auto taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_DOUBLE_EQ(taken.frame->q[0][0], 1.02);  // 2 ms away beats 8 ms
  EXPECT_DOUBLE_EQ(taken.frame->jaw[0], 0.5);
}

TEST(FrameAssembler, DropsAPairWhoseJointsAreTooFarAndSaysWhyOnce) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1, .joint_tolerance_s = 0.02});
  assembler.addLeft(100 * kMs, image(1));
  assembler.addRight(100 * kMs, image(2));
  assembler.addJoints(0, 50 * kMs, joints(0.5));
  assembler.addJoints(0, 150 * kMs, joints(1.5));
  assembler.addJaw(0, 100 * kMs, 0.0);
  const auto taken = assembler.take();
  EXPECT_FALSE(taken.frame);
  EXPECT_NE(taken.problem.find("no joints within"), std::string::npos);
  EXPECT_EQ(assembler.framesDropped(), 1U);
  EXPECT_TRUE(assembler.take().problem.empty());  // the pair is gone: not reported again
}

TEST(FrameAssembler, DropsFramesFromBeforeTheFirstJointsSilently) {
  // A console subscribing mid-stream: its first images were taken before its first joints.
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1, .joint_tolerance_s = 0.02});
  assembler.addLeft(100 * kMs, image(1));
  assembler.addRight(100 * kMs, image(1));
  assembler.addJoints(0, 133 * kMs, joints(1.33));
  assembler.addJaw(0, 133 * kMs, 0.0);
  const auto first = assembler.take();
  EXPECT_FALSE(first.frame);
  EXPECT_TRUE(first.problem.empty());
  assembler.addLeft(133 * kMs, image(2));
  assembler.addRight(133 * kMs, image(2));
  const auto second = assembler.take();
  ASSERT_TRUE(second.frame);
  EXPECT_EQ(second.frame->stamp, 133 * kMs);
}

TEST(FrameAssembler, ShowsTheNewestCompleteFrameAndDropsOlderOnes) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1});
  for (int k = 1; k <= 3; ++k) {
    const TimeNs t = k * 33 * kMs;
    assembler.addLeft(t, image(k));
    assembler.addRight(t, image(k));
    assembler.addJoints(0, t, joints(k));
    assembler.addJaw(0, t, 0.0);
  }
  assembler.addLeft(4 * 33 * kMs, image(4));  // incomplete: no right image yet
  const auto taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_EQ(taken.frame->stamp, 3 * 33 * kMs);
  EXPECT_EQ(assembler.framesDropped(), 2U);
  EXPECT_FALSE(assembler.take().frame);
  assembler.addRight(4 * 33 * kMs, image(4));
  assembler.addJoints(0, 4 * 33 * kMs, joints(4));
  assembler.addJaw(0, 4 * 33 * kMs, 0.0);
  ASSERT_TRUE(assembler.take().frame);
}

TEST(FrameAssembler, NeverGoesBackInTimeALateImageIsDroppedAndCounted) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1});
  const auto add = [&](TimeNs t, int value) {
    assembler.addLeft(t, image(value));
    assembler.addRight(t, image(value));
    assembler.addJoints(0, t, joints(0.1));
    assembler.addJaw(0, t, 0.0);
  };
  add(200 * kMs, 2);
  ASSERT_TRUE(assembler.take().frame);
  add(100 * kMs, 1);  // reordered by the link: older than the frame shown
  add(200 * kMs, 3);  // the same stamp again: shown already
  EXPECT_FALSE(assembler.take().frame);
  EXPECT_EQ(assembler.framesDropped(), 2U);
  add(233 * kMs, 4);
  const auto taken = assembler.take();
  ASSERT_TRUE(taken.frame);
  EXPECT_EQ(taken.frame->stamp, 233 * kMs);
  // After clear() (the robot side restarted) old stamps are welcome again.
  assembler.clear();
  add(100 * kMs, 5);
  ASSERT_TRUE(assembler.take().frame);
}

TEST(FrameAssembler, PairsOnlyImagesWithinTheStereoTolerance) {
  FrameAssembler assembler(FrameAssemblerOptions{.arms = 1, .stereo_tolerance_s = 0.005});
  assembler.addLeft(100 * kMs, image(1));
  assembler.addRight(110 * kMs, image(2));
  assembler.addJoints(0, 120 * kMs, joints(1));
  assembler.addJaw(0, 120 * kMs, 0.0);
  EXPECT_FALSE(assembler.take().frame);
}

TEST(FrameAssembler, ValidatesItsOptionsByName) {
  EXPECT_THROW((FrameAssembler(FrameAssemblerOptions{.arms = 0})), Error);
  try {
    FrameAssembler a(FrameAssemblerOptions{.arms = 1, .joint_tolerance_s = -1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint_tolerance_s"), std::string::npos);
  }
  FrameAssembler a(FrameAssemblerOptions{.arms = 1});
  EXPECT_THROW(a.addJoints(1, 0, joints(0)), Error);
}

}  // namespace
}  // namespace sarpd::ros1

// The console's checks on arriving frames (frame_check.hpp): each rejection, in the order the
// checks run, and that a normal frame passes.

#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/console/frame_check.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::console {
namespace {

const cv::Size kSize(64, 48);

DelayedFrame goodFrame(TimeNs stamp, int seed) {
  DelayedFrame f;
  f.stamp = stamp;
  f.left = cv::Mat(kSize, CV_8UC3);
  f.right = cv::Mat(kSize, CV_8UC3);
  cv::randu(f.left, cv::Scalar::all(40 + seed), cv::Scalar::all(200));
  cv::randu(f.right, cv::Scalar::all(40 + seed), cv::Scalar::all(200));
  f.q = {kinematics::PsmJoints{0.1, 0.2, 0.15, 0.0, 0.1, -0.1},
         kinematics::PsmJoints{-0.1, 0.2, 0.12, 0.3, 0.0, 0.2}};
  f.jaw = {0.2, 0.3};
  return f;
}

TEST(FrameCheck, AGoodFrameIsAccepted) {
  const DelayedFrame first = goodFrame(100, 0);
  EXPECT_EQ(checkFrame(first, nullptr, 2, kSize), FrameRejection::kNone);
  const DelayedFrame second = goodFrame(200, 1);
  EXPECT_EQ(checkFrame(second, &first, 2, kSize), FrameRejection::kNone);
}

TEST(FrameCheck, AStampAtOrBeforeTheLastGoodFrameIsNotNewer) {
  const DelayedFrame last = goodFrame(200, 0);
  EXPECT_EQ(checkFrame(goodFrame(200, 1), &last, 2, kSize), FrameRejection::kNotNewer);
  EXPECT_EQ(checkFrame(goodFrame(100, 1), &last, 2, kSize), FrameRejection::kNotNewer);
}

TEST(FrameCheck, ANonFiniteJointOrJawOrAMissingArmIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  DelayedFrame f = goodFrame(100, 0);
  f.q[1][3] = nan;
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNonFiniteJoints);
  f = goodFrame(100, 0);
  f.jaw[0] = inf;
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNonFiniteJoints);
  f = goodFrame(100, 0);
  f.q.pop_back();
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNonFiniteJoints);
}

// dVRK's setpoint_js beside measured_js: none is fine, one per arm is, anything else is not.
TEST(FrameCheck, SetpointJointsAreForEveryArmOrNoneAndFinite) {
  DelayedFrame f = goodFrame(100, 0);
  f.q_setpoint = f.q;
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNone);
  f.q_setpoint.pop_back();
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNonFiniteJoints);
  f.q_setpoint = f.q;
  f.q_setpoint[0][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNonFiniteJoints);
}

TEST(FrameCheck, ImagesOfAnotherSizeTypeOrNoneAreBad) {
  DelayedFrame f = goodFrame(100, 0);
  f.right = cv::Mat();
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kBadImages);
  f = goodFrame(100, 0);
  f.left = cv::Mat(kSize, CV_8UC1, cv::Scalar(100));  // grey beside colour: a mixed-up pair
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kBadImages);
  f = goodFrame(100, 0);
  f.left = cv::Mat(kSize, CV_16UC1, cv::Scalar(100));
  f.right = f.left.clone();
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kBadImages);
  f = goodFrame(100, 0);
  EXPECT_EQ(checkFrame(f, nullptr, 2, cv::Size(65, 48)), FrameRejection::kBadImages);
}

TEST(FrameCheck, AGreyCamerasPairIsTakenAndCheckedLikeAColourOne) {
  DelayedFrame f = goodFrame(100, 0);
  cv::cvtColor(f.left, f.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(f.right, f.right, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNone);
  DelayedFrame black = f;
  black.left = cv::Mat(kSize, CV_8UC1, cv::Scalar(4));
  EXPECT_EQ(checkFrame(black, nullptr, 2, kSize), FrameRejection::kBlack);
  DelayedFrame frozen = f;
  frozen.stamp = 200;
  frozen.q[0][0] += 0.01;
  EXPECT_EQ(checkFrame(frozen, &f, 2, kSize), FrameRejection::kFrozen);
}

TEST(FrameCheck, ABlackImageInEitherEyeIsRefusedADarkOneIsNot) {
  DelayedFrame f = goodFrame(100, 0);
  f.left = cv::Mat::zeros(kSize, CV_8UC3);
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kBlack);
  f = goodFrame(100, 0);
  f.right.setTo(cv::Scalar(3, 5, 7));  // a little noise on black is still black
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kBlack);
  f = goodFrame(100, 0);
  f.left.setTo(cv::Scalar(2, 2, 12));  // one channel above the threshold: dark red, not black
  EXPECT_EQ(checkFrame(f, nullptr, 2, kSize), FrameRejection::kNone);
}

TEST(FrameCheck, TheSameImagesUnderANewStampWhileTheArmsMoveAreFrozenBufferOrCopy) {
  const DelayedFrame last = goodFrame(100, 0);
  DelayedFrame still = last;
  still.stamp = 200;
  // The arms where they were: the image agrees with the joints (a dataset's robot at rest).
  EXPECT_EQ(checkFrame(still, &last, 2, kSize), FrameRejection::kNone);
  DelayedFrame same_buffer = last;
  same_buffer.stamp = 200;
  same_buffer.q[1][2] += 1e-4;  // 0.1 mm of insertion
  EXPECT_EQ(checkFrame(same_buffer, &last, 2, kSize), FrameRejection::kFrozen);
  DelayedFrame copy = last;
  copy.stamp = 200;
  copy.jaw[0] += 0.01;
  copy.left = last.left.clone();
  copy.right = last.right.clone();
  EXPECT_EQ(checkFrame(copy, &last, 2, kSize), FrameRejection::kFrozen);
  // One pixel differs: a live camera.
  copy.left.at<cv::Vec3b>(10, 10)[1] ^= 1;
  EXPECT_EQ(checkFrame(copy, &last, 2, kSize), FrameRejection::kNone);
  // One eye frozen alone is not a frozen capture (the stereo pair is taken together).
  DelayedFrame one_eye = goodFrame(200, 1);
  one_eye.left = last.left;
  EXPECT_EQ(checkFrame(one_eye, &last, 2, kSize), FrameRejection::kNone);
}

TEST(FrameCheck, OptionsAndNames) {
  EXPECT_NE(testing::errorOf([] {
              FrameCheckOptions{.black_max_mean = -1.0}.validate();
            }).find("FrameCheckOptions.black_max_mean"),
            std::string::npos);
  EXPECT_EQ(toString(FrameRejection::kFrozen), "frozen");
  RejectedInputs r;
  r.frames[static_cast<std::size_t>(FrameRejection::kBlack)] = 3;
  r.master_commands = 2;
  EXPECT_EQ(r.total(), 5U);
}

}  // namespace
}  // namespace sarpd::console

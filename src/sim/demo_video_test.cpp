#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/demo_video.hpp>

namespace sarpd::sim {
namespace {

constexpr int kW = 320;  // one eye
constexpr int kH = 240;
constexpr TimeNs kMs = 1'000'000;

cv::Mat eye(cv::Scalar bgr) {
  return {cv::Size(kW, kH), CV_8UC3, bgr};
}

struct Sent {
  cv::Mat frame;
  double progress = 0.0;
};

// A pixel well inside a quarter of the frame, below its label (in the bottom quarters, the
// right eye's half).
cv::Vec3b bottomRightLeftEye(const cv::Mat& f) {
  return f.at<cv::Vec3b>(kH + kH * 3 / 8, kW + kW / 4);
}
cv::Vec3b bottomRight(const cv::Mat& f) {
  return f.at<cv::Vec3b>(kH + kH * 3 / 8, kW + kW * 3 / 4);
}
cv::Vec3b bottomLeft(const cv::Mat& f) {
  return f.at<cv::Vec3b>(kH + kH * 3 / 8, kW * 3 / 4);
}
cv::Vec3b top(const cv::Mat& f) {
  return f.at<cv::Vec3b>(kH / 2, kW);
}

TEST(DemoVideo, AFrameWaitsForItsFutureViewAndFramesComeOutInOrder) {
  std::vector<Sent> sent;
  DemoVideo video(100 * kMs, 1000 * kMs, [&](const cv::Mat& f, double p) {
    sent.push_back({f.clone(), p});
  });
  const cv::Mat ar(cv::Size(2 * kW, kH), CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat delayed = eye({40, 50, 60});
  video.displayed(0, ar, delayed, delayed);
  video.displayed(33 * kMs, ar, delayed, delayed);
  video.displayed(66 * kMs, ar, delayed, delayed);
  // Taken before any displayed frame's commands executed: no frame is finished.
  video.taken(50 * kMs, eye({0, 0, 200}), eye({0, 0, 200}));
  EXPECT_TRUE(sent.empty());
  EXPECT_EQ(video.held(), 3U);
  // d/2 after the first display: its future; then the second's.
  video.taken(100 * kMs, eye({200, 0, 0}), eye({200, 0, 0}));
  ASSERT_EQ(sent.size(), 1U);
  video.taken(133 * kMs, eye({0, 200, 0}), eye({0, 200, 0}));
  ASSERT_EQ(sent.size(), 2U);
  // The third's future never comes: finish() sends it with the neutral fill.
  video.finish();
  ASSERT_EQ(sent.size(), 3U);
  EXPECT_EQ(video.held(), 0U);

  for (const Sent& s : sent) {
    EXPECT_EQ(s.frame.size(), cv::Size(2 * kW, kH + kH / 2));
    EXPECT_EQ(top(s.frame), cv::Vec3b(10, 20, 30));
    EXPECT_EQ(bottomLeft(s.frame), cv::Vec3b(40, 50, 60));
  }
  EXPECT_EQ(bottomRight(sent[0].frame), cv::Vec3b(200, 0, 0));
  EXPECT_EQ(bottomRight(sent[1].frame), cv::Vec3b(0, 200, 0));
  EXPECT_EQ(bottomRight(sent[2].frame), cv::Vec3b(96, 96, 96));
  EXPECT_DOUBLE_EQ(sent[0].progress, 0.0);
  EXPECT_DOUBLE_EQ(sent[2].progress, 0.066);
}

TEST(DemoVideo, TakesAGreyCamerasImages) {
  std::vector<cv::Mat> sent;
  DemoVideo video(0, 1, [&](const cv::Mat& f, double) { sent.push_back(f.clone()); });
  const cv::Mat grey(cv::Size(kW, kH), CV_8UC1, cv::Scalar(77));
  video.displayed(0, cv::Mat(cv::Size(2 * kW, kH), CV_8UC3, cv::Scalar(1, 2, 3)), grey, grey);
  video.taken(0, cv::Mat(cv::Size(kW, kH), CV_8UC1, cv::Scalar(150)), grey);
  ASSERT_EQ(sent.size(), 1U);
  EXPECT_EQ(bottomLeft(sent[0]), cv::Vec3b(77, 77, 77));
  // The future view's left eye, then its right.
  EXPECT_EQ(bottomRightLeftEye(sent[0]), cv::Vec3b(150, 150, 150));
  EXPECT_EQ(bottomRight(sent[0]), cv::Vec3b(77, 77, 77));
}

TEST(DemoVideo, WithoutASinkHoldsNothing) {
  DemoVideo video(100 * kMs, 1000 * kMs, {});
  const cv::Mat ar(cv::Size(2 * kW, kH), CV_8UC3, cv::Scalar(0, 0, 0));
  video.displayed(0, ar, eye({0, 0, 0}), eye({0, 0, 0}));
  EXPECT_EQ(video.held(), 0U);
  video.finish();
}

TEST(DemoVideo, RefusesANegativeDelay) {
  EXPECT_THROW(DemoVideo(-1, 1000, {}), Error);
}

}  // namespace
}  // namespace sarpd::sim

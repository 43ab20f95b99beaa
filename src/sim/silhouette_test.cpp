#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/silhouette.hpp>

namespace sarpd::sim {
namespace {

cv::Mat rectMask(cv::Size size, cv::Rect r, std::uint8_t value = 255) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  m(r).setTo(value);
  return m;
}

TEST(Silhouette, IoUOfOverlappingRectangles) {
  // a: 10x10 at (0,0); b: 10x10 at (5,0): overlap 5x10 = 50, union 100 + 100 - 50 = 150.
  const cv::Size size(40, 30);
  const auto iou = maskIoU(rectMask(size, {0, 0, 10, 10}), rectMask(size, {5, 0, 10, 10}));
  ASSERT_TRUE(iou.has_value());
  EXPECT_DOUBLE_EQ(*iou, 50.0 / 150.0);
  const MaskOverlap o = maskOverlap(rectMask(size, {0, 0, 10, 10}), rectMask(size, {5, 0, 10, 10}));
  EXPECT_EQ(o.intersection, 50u);
  EXPECT_EQ(o.union_, 150u);
}

TEST(Silhouette, IdenticalDisjointAndContained) {
  const cv::Size size(20, 20);
  const cv::Mat a = rectMask(size, {2, 3, 6, 4});
  EXPECT_DOUBLE_EQ(*maskIoU(a, a), 1.0);
  EXPECT_DOUBLE_EQ(*maskIoU(a, rectMask(size, {12, 12, 5, 5})), 0.0);
  // 2x2 inside 4x4: 4 / 16.
  EXPECT_DOUBLE_EQ(*maskIoU(rectMask(size, {0, 0, 4, 4}), rectMask(size, {1, 1, 2, 2})), 0.25);
}

TEST(Silhouette, AnyNonZeroValueIsInside) {
  // 1 & 2 == 0 bitwise: the overlap must still count.
  const cv::Size size(10, 10);
  const auto iou = maskIoU(rectMask(size, {0, 0, 4, 4}, 1), rectMask(size, {0, 0, 4, 2}, 2));
  EXPECT_DOUBLE_EQ(*iou, 8.0 / 16.0);
}

TEST(Silhouette, EmptyMasks) {
  const cv::Mat none = cv::Mat::zeros(8, 8, CV_8UC1);
  EXPECT_FALSE(maskIoU(none, none).has_value());
  EXPECT_DOUBLE_EQ(*maskIoU(none, rectMask({8, 8}, {0, 0, 2, 2})), 0.0);
  EXPECT_DOUBLE_EQ(*maskIoU(rectMask({8, 8}, {0, 0, 2, 2}), none), 0.0);
}

TEST(Silhouette, MismatchThrows) {
  const cv::Mat a = cv::Mat::zeros(8, 8, CV_8UC1);
  EXPECT_THROW((void)maskIoU(a, cv::Mat::zeros(8, 9, CV_8UC1)), Error);
  EXPECT_THROW((void)maskIoU(a, cv::Mat::zeros(8, 8, CV_8UC3)), Error);
  EXPECT_THROW((void)maskIoU(cv::Mat::zeros(8, 8, CV_32F), a), Error);
  EXPECT_THROW((void)maskIoU(cv::Mat(), a), Error);
  try {
    (void)maskIoU(a, cv::Mat::zeros(8, 9, CV_8UC1));
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("8x8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9x8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sarpd::sim

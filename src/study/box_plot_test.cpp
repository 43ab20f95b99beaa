#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/study/box_plot.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::study {
namespace {

TEST(BoxPlot, QuantilesInterpolateLinearly) {
  // Type 7 on 1..5: q1 = 2, median 3, q3 = 4; on 1..4: q1 = 1.75, median 2.5, q3 = 3.25.
  const std::vector<double> five{5, 3, 1, 4, 2};
  EXPECT_DOUBLE_EQ(quantile(five, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(quantile(five, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile(five, 0.75), 4.0);
  const std::vector<double> four{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(quantile(four, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(four, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(four, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile(four, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(four, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{7}, 0.3), 7.0);
}

TEST(BoxPlot, WhiskersAndOutliers) {
  // 1..9 and 40: q1 = 3.25, q3 = 7.75, IQR 4.5, fences -3.5 and 14.5.
  const std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 40};
  const BoxStats s = boxStats(v);
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_DOUBLE_EQ(s.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(s.whisker_high, 9.0);
  ASSERT_EQ(s.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outliers[0], 40.0);
  EXPECT_NE(sarpd::testing::errorOf([] { (void)boxStats(std::vector<double>{}); }).find("without"),
            std::string::npos);
}

TEST(BoxPlot, RendersAPng) {
  BoxPlot plot{"Weighted error", "weighted error", {"a", "b"}, {{1, 2, 3, 4, 20}, {2, 2, 2}}};
  const std::string png = renderBoxPlotPng(plot, {640, 480});
  const cv::Mat image =
      cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  cv::Scalar mean, sd;
  cv::meanStdDev(image, mean, sd);
  EXPECT_GT(sd[0] + sd[1] + sd[2], 1.0);  // not one colour
  plot.labels.pop_back();
  EXPECT_NE(sarpd::testing::errorOf([&] { (void)renderBoxPlotPng(plot); }).find("1 labels"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::study

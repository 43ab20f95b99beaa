// The checkerboard: its corners, its size text, and detection on a drawn board.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/calibration/checkerboard.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::calibration {
namespace {

TEST(Checkerboard, CornersRunAlongRowsFromTheFirstInnerCorner) {
  const CheckerboardSpec board{4, 3, 0.01};
  const std::vector<geometry::Vec3> c = boardCorners(board);
  ASSERT_EQ(c.size(), 12U);
  EXPECT_TRUE(c[0].isApprox(geometry::Vec3(0, 0, 0)));
  EXPECT_TRUE(c[3].isApprox(geometry::Vec3(0.03, 0, 0)));
  EXPECT_TRUE(c[4].isApprox(geometry::Vec3(0, 0.01, 0)));
  EXPECT_TRUE(boardCorners(board, 2.0)[11].isApprox(geometry::Vec3(6, 4, 0)));
}

TEST(Checkerboard, SizeTextAndValidation) {
  EXPECT_EQ(parseBoardSize("8x5", "--board"), std::make_pair(8, 5));
  EXPECT_EQ(parseBoardSize(" 10X7 ", "--board"), std::make_pair(10, 7));
  EXPECT_NE(
      sarpd::testing::errorOf([] { (void)parseBoardSize("8by5", "--board"); }).find("--board"),
      std::string::npos);
  CheckerboardSpec square{6, 6, 0.01};
  EXPECT_NE(sarpd::testing::errorOf([&] { square.validate(); }).find("rows"), std::string::npos);
  CheckerboardSpec tiny{8, 5, 0.0};
  EXPECT_NE(sarpd::testing::errorOf([&] { tiny.validate(); }).find("square_m"), std::string::npos);
}

TEST(Checkerboard, FindsTheCornersOfADrawnBoard) {
  // 9 x 6 squares of 24 px from (100, 80): inner corners at (124 + 24 c, 104 + 24 r) - 0.5 (the
  // pixel centres of OpenCV's drawing lie at integer coordinates; a square's edge between).
  cv::Mat image(400, 500, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c)
      if ((r + c) % 2 == 0)
        cv::rectangle(image, cv::Rect(100 + 24 * c, 80 + 24 * r, 24, 24), cv::Scalar(0, 0, 0),
                      cv::FILLED);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  const CheckerboardSpec board{8, 5, 0.003};
  const auto corners = detectCheckerboard(image, board);
  ASSERT_TRUE(corners.has_value());
  ASSERT_EQ(corners->size(), 40U);
  // Either end may come first; compare with the nearer reading.
  std::vector<geometry::Vec2> expected;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 8; ++c)
      expected.emplace_back(123.5 + 24 * c, 103.5 + 24 * r);
  const auto error = [&](const std::vector<geometry::Vec2>& found) {
    double worst = 0.0;
    for (std::size_t i = 0; i < found.size(); ++i)
      worst = std::max(worst, (found[i] - expected[i]).norm());
    return worst;
  };
  EXPECT_LT(std::min(error(*corners), error(reversedCorners(*corners))), 0.15);
  EXPECT_FALSE(detectCheckerboard(cv::Mat(400, 500, CV_8UC3, cv::Scalar(128, 128, 128)), board));
  EXPECT_FALSE(detectCheckerboard(cv::Mat(), board));
}

}  // namespace
}  // namespace sarpd::calibration

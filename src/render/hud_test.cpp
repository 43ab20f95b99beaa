#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>

namespace sarpd::render {
namespace {

TEST(Hud, LinesNameDelayFpsAndTools) {
  HudInfo info;
  info.delay_s = 0.25;
  info.fps = 59.94;
  info.tools = {{"PSM1", "ok", 0.5F}, {"PSM2", "lost", 1.0F}};
  const auto lines = hudLines(info);
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[0], "delay 250 ms");
  EXPECT_EQ(lines[1], "fps 59.9");
  EXPECT_EQ(lines[2], "PSM1: ok, alpha 0.50");
  EXPECT_EQ(lines[3], "PSM2: lost, alpha 1.00");
}

TEST(Hud, ImageIsPremultipliedWithTextAndBox) {
  const cv::Mat hud = renderHud({"delay 250 ms", "fps 60.0"});
  ASSERT_FALSE(hud.empty());
  EXPECT_EQ(hud.type(), CV_8UC4);
  int text = 0;
  for (int y = 0; y < hud.rows; ++y) {
    for (int x = 0; x < hud.cols; ++x) {
      const cv::Vec4b p = hud.at<cv::Vec4b>(y, x);
      for (int c = 0; c < 3; ++c)
        ASSERT_LE(p[c], p[3]);  // premultiplied
      if (p[0] > 128) ++text;
      ASSERT_GE(p[3], 150);  // the box is 60 % opaque everywhere
    }
  }
  EXPECT_GT(text, 20);
  EXPECT_TRUE(renderHud({}).empty());
  EXPECT_THROW((void)renderHud({"x"}, HudOptions{.font_scale = 0.0}), Error);
}

}  // namespace
}  // namespace sarpd::render

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>

namespace sarpd::render {
namespace {

TEST(Hud, LinesNameDelayFpsAndTools) {
  HudInfo info;
  info.delay_s = 0.25;
  info.fps = 59.94;
  info.tools = {{"PSM1", "ok", 0.5F, ""}, {"PSM2", "lost", 1.0F, ""}};
  const auto lines = hudLines(info);
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[0].text, "delay 250 ms");
  EXPECT_EQ(lines[1].text, "fps 59.9");
  EXPECT_EQ(lines[2].text, "PSM1: ok, alpha 0.50");
  EXPECT_EQ(lines[3].text, "PSM2: lost, alpha 1.00");
  for (const HudLine& line : lines)
    EXPECT_FALSE(line.alert) << line.text;
}

TEST(Hud, AnUncertainToolAndTheAlertsAreAlertLinesAfterTheStatus) {
  HudInfo info;
  info.tools = {{"PSM1", "tracking 90%", 0.5F, ""}, {"PSM2", "lost 10%", 1.0F, "lost"}};
  info.alerts = {"VIDEO STALE 1.2 s"};
  const auto lines = hudLines(info);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_FALSE(lines[2].alert);
  EXPECT_TRUE(lines[3].alert);
  EXPECT_EQ(lines[3].text, "PSM2: UNCERTAIN (lost), lost 10%, alpha 1.00");
  EXPECT_TRUE(lines[4].alert);
  EXPECT_EQ(lines[4].text, "VIDEO STALE 1.2 s");
}

TEST(Hud, AlertLinesAreRedAndTheOthersWhite) {
  const cv::Mat hud = renderHud({{"PSM1: ok", false}, {"VIDEO STALE 1.2 s", true}});
  ASSERT_FALSE(hud.empty());
  int white = 0;
  int red = 0;
  for (int y = 0; y < hud.rows; ++y) {
    for (int x = 0; x < hud.cols; ++x) {
      const cv::Vec4b p = hud.at<cv::Vec4b>(y, x);
      if (p[2] < 200) continue;  // not text
      const bool upper = y < hud.rows / 2;
      if (p[0] > 200 && p[1] > 200) {
        EXPECT_TRUE(upper) << "white text in the alert's row " << y;
        ++white;
      } else if (p[0] < 100 && p[1] < 100) {
        EXPECT_FALSE(upper) << "red text in the status row " << y;
        ++red;
      }
    }
  }
  EXPECT_GT(white, 20);
  EXPECT_GT(red, 20);
}

TEST(Hud, ImageIsPremultipliedWithTextAndBox) {
  const cv::Mat hud = renderHud({{"delay 250 ms"}, {"fps 60.0"}});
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
  EXPECT_THROW((void)renderHud({{"x"}}, HudOptions{.font_scale = 0.0}), Error);
}

}  // namespace
}  // namespace sarpd::render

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

// A moving endoscope's line: after the tools, before the alerts, white; none without it.
TEST(Hud, TheCameraLineComesBeforeTheAlerts) {
  HudInfo info;
  info.tools = {{"PSM1", "tracking 90%", 0.5F, ""}};
  info.alerts = {"VIDEO STALE 1.2 s"};
  EXPECT_EQ(hudLines(info).size(), 4U);
  info.camera = "camera: predicted, dynamic 21 ms, 3/4 joints";
  const auto lines = hudLines(info);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_EQ(lines[3].text, info.camera);
  EXPECT_FALSE(lines[3].alert);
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

// A busy HUD: two tools, one uncertain, and two alerts, as the storm of faults shows it.
std::vector<HudLine> busyHud() {
  HudInfo info;
  info.delay_s = 1.0;
  info.fps = 30.0;
  info.tools = {{"PSM1", "tracking 92%, clutch", 0.8F, ""}, {"PSM2", "tracking 53%", 0.2F, "lost"}};
  info.alerts = {"VIDEO STALE 1.2 s", "PSM2 NOT READY: fault: no commands sent"};
  return hudLines(info);
}

TEST(Hud, TextIsSizedToTheDisplay) {
  const std::vector<HudLine> lines = hudLines({.delay_s = 1.0, .fps = 30.0, .tools = {}});
  const cv::Mat sd = renderHudWithin(lines, {720, 576});
  const cv::Mat hd = renderHudWithin(lines, {1920, 1080});
  // Same text, 1080 / 576 = 1.875 times the rows: the HUD grows with the display.
  EXPECT_EQ(sd.size(), renderHud(lines).size());  // the defaults are the 576-row display's
  EXPECT_GT(hd.rows, 1.6 * sd.rows);
  EXPECT_LT(hd.rows, 2.2 * sd.rows);
  EXPECT_DOUBLE_EQ(hudOptionsFor({1920, 1080}).font_scale, 0.5 * 1080.0 / 576.0);
}

TEST(Hud, CoversAtMostATenthOfTheDisplay) {
  const std::vector<HudLine> lines = busyHud();
  for (const cv::Size display : {cv::Size(360, 288), cv::Size(640, 480), cv::Size(720, 576),
                                 cv::Size(1280, 720), cv::Size(1920, 1080)}) {
    const cv::Mat hud = renderHudWithin(lines, display);
    ASSERT_FALSE(hud.empty());
    EXPECT_LE(static_cast<double>(hud.total()), 0.10 * display.area())
        << display.width << "x" << display.height << ": HUD " << hud.cols << "x" << hud.rows;
    EXPECT_LE(hud.cols, display.width);
  }
  // Left to the defaults at 360x288, the same lines would cover far more.
  EXPECT_GT(static_cast<double>(renderHud(lines).total()), 0.10 * 360 * 288);
}

TEST(Hud, WithinRefusesAnEmptyDisplayOrShare) {
  const std::vector<HudLine> lines = busyHud();
  EXPECT_THROW((void)renderHudWithin(lines, {0, 576}), Error);
  EXPECT_THROW((void)renderHudWithin(lines, {720, 576}, 0.0), Error);
  EXPECT_THROW((void)renderHudWithin(lines, {720, 576}, 1.5), Error);
}

}  // namespace
}  // namespace sarpd::render

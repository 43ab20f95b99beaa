// DisplayWindow: the console's second display. Needs an X display (CTest runs it under Xvfb:
// render_gl_test.window_under_xvfb); without one it skips.

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/display_window.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::render {
namespace {

bool haveDisplay() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

TEST(DisplayWindow, EachEyeInItsOwnWindow) {
  if (!haveDisplay()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a";
  const camera::StereoRig rig =
      camera::readOpenCvStereoCalibration(sarpd::davinciCalibrationFile(), 1e-3);
  // The renderer's context: a hidden window (displays can share only with a window).
  GlContext main({.kind = GlContextKind::kWindow, .width = 64, .height = 64, .visible = false});
  StereoArRenderer renderer(rig);
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  renderer.addTool(buildToolMeshes(psm.tool().geometry));
  std::vector<ToolFrameInput> tools(1);
  tools[0].fk = psm.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.4, -0.3}, 0.6);
  tools[0].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[0].fk, geometry::Vec3(0.0, 0.0, 0.08), geometry::Vec3(0.5, -0.45, 0.75));
  tools[0].alpha = 1.0F;
  const cv::Mat left(rig.left.height, rig.left.width, CV_8UC3, cv::Scalar(40, 0, 0));
  const cv::Mat right(rig.right.height, rig.right.width, CV_8UC3, cv::Scalar(0, 40, 0));
  renderer.setImages(left, right);

  // Same size as the eye, so the blit copies pixels: the capture equals readEye exactly.
  DisplayWindow left_display(main, {.width = rig.left.width,
                                    .height = rig.left.height,
                                    .visible = false,
                                    .layout = OutputLayout::kLeftOnly});
  DisplayWindow right_display(main, {.width = rig.right.width,
                                     .height = rig.right.height,
                                     .visible = false,
                                     .layout = OutputLayout::kRightOnly});
  renderer.render(tools);
  const cv::Mat left_shown = left_display.showAndCapture(renderer);
  const cv::Mat right_shown = right_display.showAndCapture(renderer);
  const cv::Mat left_eye = renderer.readEye(Eye::kLeft);
  const cv::Mat right_eye = renderer.readEye(Eye::kRight);
  EXPECT_GT(cv::countNonZero(cv::Mat(left_eye != left).reshape(1)), 1000);  // the tool is there
  EXPECT_EQ(cv::norm(left_shown, left_eye, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(right_shown, right_eye, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(left_shown, right_shown, cv::NORM_INF), 0.0);

  // The next frame (tool moved) reaches the displays too.
  tools[0].T_cam_base.translation().x() += 0.01;
  renderer.render(tools);
  const cv::Mat next = left_display.showAndCapture(renderer);
  EXPECT_EQ(cv::norm(next, renderer.readEye(Eye::kLeft), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(next, left_eye, cv::NORM_INF), 0.0);
  left_display.show(renderer);  // and without reading back
  EXPECT_NO_THROW(checkGl("after show"));
}

TEST(DisplayWindow, BadOptionsAndHeadlessMainAreErrors) {
  EXPECT_THROW(DisplayWindowOptions{.width = 0}.validate(), Error);
  EXPECT_THROW(DisplayWindowOptions{.layout = OutputLayout::kAnaglyph}.validate(), Error);
  if (!haveDisplay()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a";
  GlContext headless({.width = 16, .height = 16});
  EXPECT_THROW(DisplayWindow(headless, {.visible = false}), Error);
}

TEST(DisplayWindow, OnAMonitorByIndexOrNameAndAnUnknownOneListsThem) {
  if (!haveDisplay()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a";
  GlContext main({.kind = GlContextKind::kWindow, .width = 64, .height = 64, .visible = false});
  // Xvfb has one monitor: index 0.
  EXPECT_NO_THROW(
      DisplayWindow(main, {.width = 64, .height = 48, .visible = false, .monitor = "0"}));
  std::string message;
  try {
    DisplayWindow(main, {.visible = false, .monitor = "NoSuchMonitor"});
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("GlContextOptions.monitor: no monitor 'NoSuchMonitor'; the monitors are:"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("0 '"), std::string::npos) << message;  // the first one, by its index
  EXPECT_EQ(message.find('\n'), std::string::npos);              // one line
  EXPECT_THROW(DisplayWindow(main, {.visible = false, .monitor = "7"}), Error);
}

}  // namespace
}  // namespace sarpd::render

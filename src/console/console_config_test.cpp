// The console's configuration (console_config.hpp): every check names what is wrong, and the
// tracker's options follow the console's.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/console/console_config.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::console {
namespace {

using sarpd::testing::errorOf;
using ::testing::HasSubstr;

ConsoleConfig twoArms() {
  ConsoleConfig c;
  c.rig = camera::readOpenCvStereoCalibration(
      sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
  c.arms.resize(2);
  c.arms[0].name = "PSM1";
  c.arms[1].name = "PSM2";
  return c;
}

TEST(ConsoleConfig, AGoodOneValidates) {
  EXPECT_NO_THROW(twoArms().validate());
  EXPECT_EQ(twoArms().armNames(), (std::vector<std::string>{"PSM1", "PSM2"}));
}

TEST(ConsoleConfig, EachProblemIsNamed) {
  ConsoleConfig c = twoArms();
  c.arms.clear();
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("no arms"));
  c = twoArms();
  c.arms[1].name = "PSM1";
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("arms[1].name: 'PSM1' is given twice"));
  c = twoArms();
  c.arms[0].tool_model = "NoSuchTool";
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("NoSuchTool"));
  c = twoArms();
  c.arms[1].T_cam_base_calibrated.matrix()(0, 3) = std::nan("");
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("(PSM2).T_cam_base_calibrated"));
  c = twoArms();
  c.arms[0].mapping.scale = -1.0;
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("scale"));
  c = twoArms();
  c.options.delay_s = -0.5;
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("ConsoleOptions.delay_s"));
  c = twoArms();
  c.options.tracking_rate_hz = std::nan("");
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("ConsoleOptions.tracking_rate_hz"));
  c = twoArms();
  c.options.stale_after_s = 0.0;
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("ConsoleOptions.stale_after_s"));
  c = twoArms();
  c.options.opacity.alpha_max = 2.0;
  EXPECT_THAT(errorOf([&] { c.validate(); }), HasSubstr("alpha_max"));
}

TEST(ConsoleConfig, TheTrackerFollowsTheConsolesOptions) {
  ConsoleOptions o;
  o.tracking_eyes = tracking::TrackingEyes::kMono;
  o.tracking_acquisition = false;
  o.tracking_window_solve = false;
  tracking::HandEyeTrackerOptions t = o.trackerOptions();
  EXPECT_EQ(t.images.eyes, tracking::TrackingEyes::kMono);
  EXPECT_FALSE(t.acquisition.enabled);
  EXPECT_FALSE(t.window.enabled);
  EXPECT_EQ(t.acquisition.max_share, 0.0);  // lock-step: the same run on every machine
  o.asynchronous_tracking = true;
  EXPECT_EQ(o.trackerOptions().acquisition.max_share, 0.25);
}

}  // namespace
}  // namespace sarpd::console

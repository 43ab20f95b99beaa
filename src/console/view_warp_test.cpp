#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/console/view_warp.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/stereo_scene.hpp>

namespace sarpd::console {
namespace {

using sarpd::testing::FrontoPlane;
using sarpd::testing::StereoScene;

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(
      sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
}

/// A board 12 cm away with tissue 7 cm away over the left half of the view.
std::vector<FrontoPlane> scene() {
  return {{0.12}, {0.07, 0.0}};
}

/// The camera moved 4 mm to the right and 2 mm in, turned 3 degrees about its vertical axis.
geometry::Pose moved() {
  geometry::Vec6 x;
  x << 0.004, 0.0, 0.002, 0.0, 3.0 * M_PI / 180.0, 0.0;
  return geometry::se3Exp(x);
}

/// Mean absolute grey difference (smoothed, so a pixel's sub-pixel shift weighs little) over the
/// pixels that both images have and that lie 20 px inside the image.
double meanDifference(const cv::Mat& a, const cv::Mat& b, int neutral) {
  cv::Mat ga;
  cv::Mat gb;
  cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
  const cv::Mat has_data = ga != neutral;
  cv::GaussianBlur(ga, ga, cv::Size(0, 0), 2.0);
  cv::GaussianBlur(gb, gb, cv::Size(0, 0), 2.0);
  cv::Mat diff;
  cv::absdiff(ga, gb, diff);
  cv::Mat inside = cv::Mat::zeros(a.size(), CV_8UC1);
  inside(cv::Rect(20, 20, a.cols - 40, a.rows - 40)).setTo(255);
  cv::Mat eroded;
  cv::erode(has_data, eroded, cv::Mat(), cv::Point(-1, -1), 6);
  return cv::mean(diff, eroded & inside)[0];
}

class ViewWarpTest : public ::testing::Test {
 protected:
  ViewWarpTest() : stereo_(davinciRig()) {}
  StereoScene stereo_;
};

// The delayed pair warped to the moved camera looks like what the moved camera sees, in both
// eyes, far more than the delayed pair itself does; what the delayed cameras did not see (the
// right edge, beyond their view) is the neutral fill.
TEST_F(ViewWarpTest, TheDelayedPairWarpedToTheMovedCameraIsWhatThatCameraSees) {
  const ViewWarp warp(stereo_.rig());
  const auto [left, right] = stereo_.images(scene());
  const auto [left_moved, right_moved] = stereo_.imagesFrom(scene(), moved());
  const WarpedView view = warp.warp(left, right, moved(), 0.1);
  EXPECT_EQ(view.depth, ViewDepthStatus::kMeasured);
  EXPECT_GT(view.valid_depth_share, 0.5);
  ASSERT_EQ(view.left.size(), left.size());
  ASSERT_EQ(view.right.size(), right.size());
  const int grey = warp.options().neutral_grey;
  const double unwarped_left = meanDifference(left, left_moved, grey);
  const double warped_left = meanDifference(view.left, left_moved, grey);
  const double warped_right = meanDifference(view.right, right_moved, grey);
  const double unwarped_right = meanDifference(right, right_moved, grey);
  EXPECT_LT(warped_left, 0.35 * unwarped_left) << warped_left << " vs " << unwarped_left;
  EXPECT_LT(warped_right, 0.35 * unwarped_right) << warped_right << " vs " << unwarped_right;
  EXPECT_GT(view.no_data_share, 0.01);
  EXPECT_LT(view.no_data_share, 0.3);
}

// Not moving, the warp gives the delayed images back (to the interpolation's rounding).
TEST_F(ViewWarpTest, WithoutMotionTheImagesComeBack) {
  const ViewWarp warp(stereo_.rig());
  const auto [left, right] = stereo_.images(scene());
  const WarpedView view = warp.warp(left, right, geometry::Pose::Identity(), 0.1);
  EXPECT_LT(meanDifference(view.left, left, warp.options().neutral_grey), 1.0);
  EXPECT_LT(meanDifference(view.right, right, warp.options().neutral_grey), 1.0);
  EXPECT_LT(view.no_data_share, 0.01);
}

// A pair with no texture gives no depth: the view is warped on the caller's plane, and says so;
// without a right image, only the left eye is warped, on the plane.
TEST_F(ViewWarpTest, WithoutDepthTheViewIsWarpedOnAPlaneAndSaysSo) {
  const ViewWarp warp(stereo_.rig());
  const cv::Size size(stereo_.rig().left.width, stereo_.rig().left.height);
  const cv::Mat flat(size, CV_8UC3, cv::Scalar(90, 90, 90));
  const WarpedView view = warp.warp(flat, flat, moved(), 0.1);
  EXPECT_EQ(view.depth, ViewDepthStatus::kNoValidPixels);
  EXPECT_EQ(view.valid_depth_share, 0.0);
  EXPECT_GT(view.no_data_share, 0.01);
  const auto [left, right] = stereo_.images(scene());
  const WarpedView mono = warp.warp(left, cv::Mat(), moved(), 0.12);
  EXPECT_EQ(mono.depth, ViewDepthStatus::kMonoCamera);
  EXPECT_TRUE(mono.right.empty());
  EXPECT_EQ(mono.left.size(), left.size());
}

TEST_F(ViewWarpTest, BadInputAndOptionsAreNamed) {
  const ViewWarp warp(stereo_.rig());
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar::all(0));
  const auto [left, right] = stereo_.images(scene());
  EXPECT_THROW((void)warp.warp(small, small, moved(), 0.1), Error);
  EXPECT_THROW((void)warp.warp(left, right, moved(), 0.0), Error);
  geometry::Pose nan = moved();
  nan.translation().x() = std::nan("");
  EXPECT_THROW((void)warp.warp(left, right, nan, 0.1), Error);
  for (const auto& [field, options] : std::vector<std::pair<std::string, ViewWarpOptions>>{
           {"fill_holes_px", ViewWarpOptions{.fill_holes_px = -1}},
           {"iterations", ViewWarpOptions{.iterations = 0}},
           {"neutral_grey", ViewWarpOptions{.neutral_grey = 300}},
           {"depth", ViewWarpOptions{.depth = {.scale = 0.0}}}}) {
    try {
      ViewWarp w(stereo_.rig(), options);
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ViewWarpOptions." + field), std::string::npos)
          << e.what();
    }
  }
}

// The holes take the mean around them, what is still unknown the median; an empty map stays 0.
TEST(FilledDepth, HolesTakeTheirSurroundingsThenTheMedian) {
  camera::DepthMap d;
  d.z_left_m = cv::Mat::zeros(40, 40, CV_32FC1);
  d.z_left_m(cv::Rect(0, 0, 10, 40)).setTo(0.1);
  d.z_left_m(cv::Rect(12, 0, 8, 40)).setTo(0.1);
  const cv::Mat filled = filledDepth(d, 3);
  EXPECT_FLOAT_EQ(filled.at<float>(20, 10), 0.1F);  // a hole between two known strips
  EXPECT_FLOAT_EQ(filled.at<float>(20, 35), 0.1F);  // far from any: the median
  camera::DepthMap empty;
  empty.z_left_m = cv::Mat::zeros(8, 8, CV_32FC1);
  EXPECT_EQ(cv::countNonZero(filledDepth(empty, 3)), 0);
}

}  // namespace
}  // namespace sarpd::console

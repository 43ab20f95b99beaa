#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_depth.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/testing/stereo_scene.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

using sarpd::testing::FrontoPlane;
using sarpd::testing::StereoScene;

/// A plane at z over the whole view.
std::vector<FrontoPlane> plane(double z) {
  return {{z}};
}

/// near_z over the left camera's normalised x < split_x, far_z behind it.
std::vector<FrontoPlane> step(double near_z, double far_z, double split_x) {
  return {{near_z, split_x}, {far_z}};
}

/// The median absolute depth error and the share of valid pixels over the map's roi.
struct RoiFigures {
  double median_error_m = 0.0;
  double valid_share = 0.0;
};

RoiFigures figures(const StereoScene& scene, const DepthMap& map,
                   const std::vector<FrontoPlane>& planes) {
  std::vector<double> errors;
  for (int v = map.roi.y; v < map.roi.br().y; ++v)
    for (int u = map.roi.x; u < map.roi.br().x; ++u) {
      const float z = map.z_left_m.at<float>(v, u);
      if (z <= 0.0F) continue;
      const double truth =
          scene.trueDepth((u + 0.5) / map.scale - 0.5, (v + 0.5) / map.scale - 0.5, planes);
      errors.push_back(std::abs(z - truth));
    }
  RoiFigures f;
  if (errors.empty()) return f;
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2),
                   errors.end());
  f.median_error_m = errors[errors.size() / 2];
  f.valid_share = static_cast<double>(errors.size()) / map.roi.area();
  return f;
}

TEST(StereoDepth, APlaneAtATenthOfAMetreIsMeasuredToAMillimetre) {
  const StereoScene scene(testing::daVinciRig());
  const auto [left, right] = scene.images(plane(0.10));
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(left, right, cv::Rect(260, 188, 200, 200));
  EXPECT_DOUBLE_EQ(map.scale, 0.5);
  EXPECT_EQ(map.z_left_m.size(), cv::Size(360, 288));
  EXPECT_EQ(map.valid_pixels, static_cast<std::size_t>(cv::countNonZero(map.z_left_m)));
  const RoiFigures f = figures(scene, map, plane(0.10));
  EXPECT_GT(f.valid_share, 0.9);
  EXPECT_LT(f.median_error_m, 0.001);
}

TEST(StereoDepth, TwoPlanesAreTold) {
  // Tissue 30 mm in front of a board: the step the occluded overlay has to see.
  const StereoScene scene(testing::daVinciRig());
  const auto [left, right] = scene.images(step(0.07, 0.10, 0.0));
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(left, right, cv::Rect(160, 150, 400, 280));
  const RoiFigures f = figures(scene, map, step(0.07, 0.10, 0.0));
  EXPECT_GT(f.valid_share, 0.8);
  EXPECT_LT(f.median_error_m, 0.001);
  // Either side of the step, well away from it.
  const cv::Point near_px(map.roi.x + 20, map.roi.y + map.roi.height / 2);
  const cv::Point far_px(map.roi.br().x - 20, map.roi.y + map.roi.height / 2);
  EXPECT_NEAR(map.z_left_m.at<float>(near_px), 0.07, 0.002);
  EXPECT_NEAR(map.z_left_m.at<float>(far_px), 0.10, 0.002);
}

TEST(StereoDepth, OnlyTheRoiIsComputed) {
  const StereoScene scene(testing::daVinciRig());
  const auto [left, right] = scene.images(plane(0.10));
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(left, right, cv::Rect(300, 250, 60, 40));
  // Every working pixel the image's rectangle touches: its half-size image, one more each side.
  EXPECT_EQ(map.roi, cv::Rect(149, 124, 32, 22));
  cv::Mat outside = map.z_left_m.clone();
  outside(map.roi).setTo(0.0F);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  EXPECT_GT(map.valid_pixels, 0U);
}

TEST(StereoDepth, NoTextureGivesNoValidPixels) {
  const StereoScene scene(testing::daVinciRig());
  const cv::Mat flat(576, 720, CV_8UC3, cv::Scalar(128, 128, 128));
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(flat, flat, cv::Rect(200, 150, 300, 250));
  EXPECT_EQ(map.valid_pixels, 0U);
  EXPECT_EQ(cv::countNonZero(map.z_left_m), 0);
}

TEST(StereoDepth, AnEmptyOrOutsideRoiGivesNoPixels) {
  const StereoScene scene(testing::daVinciRig());
  const auto [left, right] = scene.images(plane(0.10));
  const StereoDepth depth(scene.rig());
  EXPECT_EQ(depth.compute(left, right, cv::Rect()).valid_pixels, 0U);
  const DepthMap outside = depth.compute(left, right, cv::Rect(2000, 2000, 50, 50));
  EXPECT_TRUE(outside.roi.empty());
  EXPECT_EQ(outside.valid_pixels, 0U);
}

TEST(StereoDepth, GreyImagesWork) {
  const StereoScene scene(testing::daVinciRig());
  const auto [left, right] = scene.images(plane(0.10));
  cv::Mat grey_left;
  cv::Mat grey_right;
  cv::cvtColor(left, grey_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, grey_right, cv::COLOR_BGR2GRAY);
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(grey_left, grey_right, cv::Rect(260, 188, 200, 200));
  EXPECT_LT(figures(scene, map, plane(0.10)).median_error_m, 0.001);
}

TEST(StereoDepth, BadImagesAndOptionsAreRefusedByName) {
  const StereoScene scene(testing::daVinciRig());
  const StereoDepth depth(scene.rig());
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat good(576, 720, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW((void)depth.compute(small, good, cv::Rect(0, 0, 10, 10)), Error);
  EXPECT_THROW((void)depth.compute(good, cv::Mat(), cv::Rect(0, 0, 10, 10)), Error);
  const cv::Mat floats(576, 720, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW((void)depth.compute(good, floats, cv::Rect(0, 0, 10, 10)), Error);

  const auto message = [&](StereoDepthOptions o) {
    try {
      const StereoDepth d(scene.rig(), o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  StereoDepthOptions o;
  o.scale = 0.0;
  EXPECT_NE(message(o).find("StereoDepthOptions.scale"), std::string::npos) << message(o);
  o = {};
  o.max_depth_m = o.min_depth_m;
  EXPECT_NE(message(o).find("StereoDepthOptions.max_depth_m"), std::string::npos);
  o = {};
  o.block_size = 4;
  EXPECT_NE(message(o).find("StereoDepthOptions.block_size"), std::string::npos);
  o = {};
  o.uniqueness_ratio = 101;
  EXPECT_NE(message(o).find("StereoDepthOptions.uniqueness_ratio"), std::string::npos);
  StereoRig mismatched = scene.rig();
  mismatched.right = resampled(mismatched.right, 360, 288);
  EXPECT_THROW(StereoDepth{mismatched}, Error);
}

}  // namespace
}  // namespace sarpd::camera

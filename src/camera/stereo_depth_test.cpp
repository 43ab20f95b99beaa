#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_depth.hpp>
#include <sarpd/common/error.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

/// A textured surface seen by the rig: z_left_of(x, y) gives its depth in the left camera for a
/// point at normalised (x, y) = (X / Z, Y / Z); the texture is fixed on the surface's (X, Y).
class StereoScene {
 public:
  StereoScene() : rig_(testing::daVinciRig()) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> level(0, 255);
    texture_.create(1024, 1024, CV_8UC1);
    for (int r = 0; r < texture_.rows; ++r)
      for (int c = 0; c < texture_.cols; ++c)
        texture_.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(level(rng));
    cv::GaussianBlur(texture_, texture_, cv::Size(0, 0), 1.2);
    cv::normalize(texture_, texture_, 0, 255, cv::NORM_MINMAX);
  }

  const StereoRig& rig() const { return rig_; }

  /// Both images of two fronto-parallel planes: `near_z` over x < split_x (left camera's
  /// normalised x), `far_z` elsewhere.
  std::pair<cv::Mat, cv::Mat> images(double near_z, double far_z, double split_x) const {
    return {view(rig_.left, geometry::Pose::Identity(), near_z, far_z, split_x),
            view(rig_.right, rig_.T_right_left, near_z, far_z, split_x)};
  }

  /// Truth: the depth the left camera sees at its pixel (u, v).
  double trueDepth(double u, double v, double near_z, double far_z, double split_x) const {
    std::vector<cv::Point2f> in{cv::Point2f(static_cast<float>(u), static_cast<float>(v))};
    std::vector<cv::Point2f> out;
    cv::undistortPoints(in, out, cvK(rig_.left), cvD(rig_.left), cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0));
    return hit(Vec3::Zero(), Vec3(out[0].x, out[0].y, 1.0), near_z, far_z, split_x).z();
  }

 private:
  static cv::Mat cvK(const CameraModel& c) {
    return (cv::Mat_<double>(3, 3) << c.K.fx, 0, c.K.cx, 0, c.K.fy, c.K.cy, 0, 0, 1);
  }
  static cv::Mat cvD(const CameraModel& c) {
    return (cv::Mat_<double>(1, 5) << c.D.k[0], c.D.k[1], c.D.k[2], c.D.k[3], c.D.k[4]);
  }
  /// Where a ray from origin o (left camera frame) along dir meets the surface.
  static Vec3 hit(const Vec3& o, const Vec3& dir, double near_z, double far_z, double split_x) {
    const Vec3 on_near = o + dir * ((near_z - o.z()) / dir.z());
    if (on_near.x() / near_z < split_x) return on_near;
    return o + dir * ((far_z - o.z()) / dir.z());
  }
  cv::Mat view(const CameraModel& camera, const geometry::Pose& T_cam_left, double near_z,
               double far_z, double split_x) const {
    std::vector<cv::Point2f> pixels;
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u)
        pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
    std::vector<cv::Point2f> rays;
    cv::undistortPoints(pixels, rays, cvK(camera), cvD(camera), cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0));
    const geometry::Pose T_left_cam = T_cam_left.inverse();
    cv::Mat map_x(camera.height, camera.width, CV_32FC1);
    cv::Mat map_y(camera.height, camera.width, CV_32FC1);
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        const cv::Point2f& r = rays[static_cast<std::size_t>(v * camera.width + u)];
        const Vec3 dir = T_left_cam.linear() * Vec3(r.x, r.y, 1.0);
        const Vec3 p = hit(T_left_cam.translation(), dir, near_z, far_z, split_x);
        // 0.1 mm per texel, centred.
        map_x.at<float>(v, u) = static_cast<float>(p.x() / 1e-4 + 512.0);
        map_y.at<float>(v, u) = static_cast<float>(p.y() / 1e-4 + 512.0);
      }
    cv::Mat grey;
    cv::remap(texture_, grey, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }

  StereoRig rig_;
  cv::Mat texture_;
};

/// The median absolute depth error and the share of valid pixels over the map's roi.
struct RoiFigures {
  double median_error_m = 0.0;
  double valid_share = 0.0;
};

RoiFigures figures(const StereoScene& scene, const DepthMap& map, double near_z, double far_z,
                   double split_x) {
  std::vector<double> errors;
  for (int v = map.roi.y; v < map.roi.br().y; ++v)
    for (int u = map.roi.x; u < map.roi.br().x; ++u) {
      const float z = map.z_left_m.at<float>(v, u);
      if (z <= 0.0F) continue;
      const double truth = scene.trueDepth((u + 0.5) / map.scale - 0.5, (v + 0.5) / map.scale - 0.5,
                                           near_z, far_z, split_x);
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
  const StereoScene scene;
  const auto [left, right] = scene.images(0.10, 0.10, 10.0);
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(left, right, cv::Rect(260, 188, 200, 200));
  EXPECT_DOUBLE_EQ(map.scale, 0.5);
  EXPECT_EQ(map.z_left_m.size(), cv::Size(360, 288));
  EXPECT_EQ(map.valid_pixels, static_cast<std::size_t>(cv::countNonZero(map.z_left_m)));
  const RoiFigures f = figures(scene, map, 0.10, 0.10, 10.0);
  EXPECT_GT(f.valid_share, 0.9);
  EXPECT_LT(f.median_error_m, 0.001);
}

TEST(StereoDepth, TwoPlanesAreTold) {
  // Tissue 30 mm in front of a board: the step the occluded overlay has to see.
  const StereoScene scene;
  const auto [left, right] = scene.images(0.07, 0.10, 0.0);
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(left, right, cv::Rect(160, 150, 400, 280));
  const RoiFigures f = figures(scene, map, 0.07, 0.10, 0.0);
  EXPECT_GT(f.valid_share, 0.8);
  EXPECT_LT(f.median_error_m, 0.001);
  // Either side of the step, well away from it.
  const cv::Point near_px(map.roi.x + 20, map.roi.y + map.roi.height / 2);
  const cv::Point far_px(map.roi.br().x - 20, map.roi.y + map.roi.height / 2);
  EXPECT_NEAR(map.z_left_m.at<float>(near_px), 0.07, 0.002);
  EXPECT_NEAR(map.z_left_m.at<float>(far_px), 0.10, 0.002);
}

TEST(StereoDepth, OnlyTheRoiIsComputed) {
  const StereoScene scene;
  const auto [left, right] = scene.images(0.10, 0.10, 10.0);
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
  const StereoScene scene;
  const cv::Mat flat(576, 720, CV_8UC3, cv::Scalar(128, 128, 128));
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(flat, flat, cv::Rect(200, 150, 300, 250));
  EXPECT_EQ(map.valid_pixels, 0U);
  EXPECT_EQ(cv::countNonZero(map.z_left_m), 0);
}

TEST(StereoDepth, AnEmptyOrOutsideRoiGivesNoPixels) {
  const StereoScene scene;
  const auto [left, right] = scene.images(0.10, 0.10, 10.0);
  const StereoDepth depth(scene.rig());
  EXPECT_EQ(depth.compute(left, right, cv::Rect()).valid_pixels, 0U);
  const DepthMap outside = depth.compute(left, right, cv::Rect(2000, 2000, 50, 50));
  EXPECT_TRUE(outside.roi.empty());
  EXPECT_EQ(outside.valid_pixels, 0U);
}

TEST(StereoDepth, GreyImagesWork) {
  const StereoScene scene;
  const auto [left, right] = scene.images(0.10, 0.10, 10.0);
  cv::Mat grey_left;
  cv::Mat grey_right;
  cv::cvtColor(left, grey_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, grey_right, cv::COLOR_BGR2GRAY);
  const StereoDepth depth(scene.rig());
  const DepthMap map = depth.compute(grey_left, grey_right, cv::Rect(260, 188, 200, 200));
  EXPECT_LT(figures(scene, map, 0.10, 0.10, 10.0).median_error_m, 0.001);
}

TEST(StereoDepth, BadImagesAndOptionsAreRefusedByName) {
  const StereoScene scene;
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

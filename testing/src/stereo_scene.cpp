// A stereo pair of textured planes, ray traced (stereo_scene.hpp).

#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/testing/stereo_scene.hpp>

namespace sarpd::testing {

namespace {

using geometry::Vec3;

cv::Mat cvK(const camera::CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.K.fx, 0, c.K.cx, 0, c.K.fy, c.K.cy, 0, 0, 1);
}

cv::Mat cvD(const camera::CameraModel& c) {
  cv::Mat d(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i)
    d.at<double>(0, i) = c.D.k[static_cast<std::size_t>(i)];
  return d;
}

/// Normalised rays of pixels through the camera's lens model.
std::vector<cv::Point2f> raysOf(const camera::CameraModel& camera,
                                const std::vector<cv::Point2f>& pixels) {
  std::vector<cv::Point2f> rays;
  cv::undistortPoints(pixels, rays, cvK(camera), cvD(camera), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0));
  return rays;
}

/// The nearest plane's point on the ray o + t dir (left camera frame); nullopt for none.
std::optional<Vec3> hit(const Vec3& o, const Vec3& dir, const std::vector<FrontoPlane>& planes) {
  std::optional<Vec3> nearest;
  for (const FrontoPlane& plane : planes) {
    const double t = (plane.z_m - o.z()) / dir.z();
    if (t <= 0.0) continue;
    const Vec3 p = o + t * dir;
    if (p.x() / p.z() >= plane.x_max) continue;
    if (!nearest || p.z() < nearest->z()) nearest = p;
  }
  return nearest;
}

}  // namespace

StereoScene::StereoScene(camera::StereoRig rig, unsigned seed) : rig_(std::move(rig)) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, 255);
  texture_.create(1024, 1024, CV_8UC1);
  for (int r = 0; r < texture_.rows; ++r)
    for (int c = 0; c < texture_.cols; ++c)
      texture_.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(level(rng));
  cv::GaussianBlur(texture_, texture_, cv::Size(0, 0), 1.2);
  cv::normalize(texture_, texture_, 0, 255, cv::NORM_MINMAX);
}

std::pair<cv::Mat, cv::Mat> StereoScene::images(const std::vector<FrontoPlane>& planes) const {
  return {view(rig_.left, geometry::Pose::Identity(), planes),
          view(rig_.right, rig_.T_right_left, planes)};
}

std::pair<cv::Mat, cv::Mat> StereoScene::imagesFrom(const std::vector<FrontoPlane>& planes,
                                                    const geometry::Pose& T_cam_scene) const {
  return {view(rig_.left, T_cam_scene, planes),
          view(rig_.right, rig_.T_right_left * T_cam_scene, planes)};
}

double StereoScene::trueDepth(double u, double v, const std::vector<FrontoPlane>& planes) const {
  const std::vector<cv::Point2f> ray =
      raysOf(rig_.left, {cv::Point2f(static_cast<float>(u), static_cast<float>(v))});
  const std::optional<Vec3> p = hit(Vec3::Zero(), Vec3(ray[0].x, ray[0].y, 1.0), planes);
  return p ? p->z() : std::numeric_limits<double>::infinity();
}

cv::Mat StereoScene::view(const camera::CameraModel& camera, const geometry::Pose& T_cam_left,
                          const std::vector<FrontoPlane>& planes) const {
  std::vector<cv::Point2f> pixels;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u)
      pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  const std::vector<cv::Point2f> rays = raysOf(camera, pixels);
  const geometry::Pose T_left_cam = T_cam_left.inverse();
  cv::Mat map_x(camera.height, camera.width, CV_32FC1, cv::Scalar(-1e6));
  cv::Mat map_y(camera.height, camera.width, CV_32FC1, cv::Scalar(-1e6));
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const cv::Point2f& r = rays[static_cast<std::size_t>(v * camera.width + u)];
      const std::optional<Vec3> p =
          hit(T_left_cam.translation(), T_left_cam.linear() * Vec3(r.x, r.y, 1.0), planes);
      if (!p) continue;
      // 0.1 mm per texel, centred; each plane's texture shifted so that two never match.
      const double shift = 97.0 * p->z() / 0.01;
      map_x.at<float>(v, u) = static_cast<float>(p->x() / 1e-4 + 512.0 + shift);
      map_y.at<float>(v, u) = static_cast<float>(p->y() / 1e-4 + 512.0);
    }
  cv::Mat grey;
  cv::remap(texture_, grey, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace sarpd::testing

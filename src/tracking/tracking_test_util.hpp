#pragma once

// What the tracking module's tests share: a barrel-distorted 720x576 camera, a calibrated
// hand-eye with the base 15 cm in front of it, the keypoints of a tool tip, random directions and
// corrections, and the error of a hand-eye over the tool's working volume.

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::tracking::test {

inline camera::CameraModel testCamera() {
  camera::CameraModel c;
  c.width = 720;
  c.height = 576;
  c.K = {850.0, 850.0, 360.0, 288.0};
  c.D = camera::Distortion::plumbBob(-0.23, 0.15, 0.0, 0.0, 0.0);
  return c;
}

/// The calibrated hand-eye: the base 15 cm in front of the camera, turned a little.
inline geometry::Pose calibrated() {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() =
      Eigen::AngleAxisd(0.3, geometry::Vec3(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  T.translation() = geometry::Vec3(0.01, -0.02, 0.15);
  return T;
}

/// Six keypoints of a tool tip in its own frame (metres): two on the shaft, two on the clevis,
/// two jaw tips; about 2.5 cm long.
inline std::vector<geometry::Vec3> toolKeypoints() {
  using geometry::Vec3;
  return {Vec3(0, 0, -0.015), Vec3(0, 0, -0.007),        Vec3(0.002, 0, 0),
          Vec3(-0.002, 0, 0), Vec3(0.003, 0.001, 0.010), Vec3(-0.003, -0.001, 0.010)};
}

inline geometry::Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return geometry::Vec3(n(rng), n(rng), n(rng)).normalized();
}

/// A correction of `mm` millimetres and `deg` degrees in random directions.
inline geometry::Pose randomCorrection(std::mt19937& rng, double mm, double deg) {
  geometry::Vec6 x;
  x << randomUnit(rng) * mm * 1e-3, randomUnit(rng) * deg * (3.14159265358979 / 180.0);
  return geometry::se3Exp(x);
}

/// The largest 3D error of T against T_true over the tool's working volume (a 6 cm cube about
/// the base origin), mm: what the overlay would show.
inline double worstErrorMm(const geometry::Pose& T, const geometry::Pose& T_true) {
  double worst = 0.0;
  for (double x : {-0.03, 0.03})
    for (double y : {-0.03, 0.03})
      for (double z : {-0.03, 0.03}) {
        const geometry::Vec3 p(x, y, z);
        worst = std::max(worst, 1e3 * (T * p - T_true * p).norm());
      }
  return worst;
}

}  // namespace sarpd::tracking::test

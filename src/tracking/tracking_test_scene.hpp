#pragma once

// The tracker tests' synthetic frames (hand_eye_tracker_test, tool_acquisition_test): a needle
// driver moving in front of a barrel-distorted camera whose calibrated hand-eye is off the truth.
// The "camera" images are drawn with the TRUE hand-eye and a look of their own (a dark shaft, a
// brighter wrist, a textured red background, blur and noise), not the templates' grey shading.

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::tracking::test {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

inline camera::StereoRig testRig() {
  camera::StereoRig rig;
  rig.left.width = 720;
  rig.left.height = 576;
  rig.left.K = {800.0, 800.0, 360.0, 288.0};
  rig.left.D = camera::Distortion::plumbBob(-0.25, 0.12, 0.0, 0.0, 0.0);
  rig.right = rig.left;
  rig.T_right_left.translation() = Vec3(-0.0055, 0.0, 0.0);
  return rig;
}

/// The true hand-eye of the dataset's PSM1 (its base beside and above the camera).
inline Pose trueHandEye() {
  Pose T = Pose::Identity();
  T.linear() << 0.8716, 0.0, 0.4903, 0.0, -1.0, 0.0, 0.4903, 0.0, -0.8716;
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  T.translation() = Vec3(0.09, 0.0, -0.05);
  return T;
}

/// translation_m / rotation_deg off the truth, in a fixed direction (by default the issue's
/// 8 mm / 4 deg).
inline Pose calibratedHandEye(double translation_m = 0.008, double rotation_deg = 4.0) {
  Vec6 x;
  x << Vec3(0.6, -0.5, 0.62).normalized() * translation_m,
      Vec3(-0.3, 0.8, 0.5).normalized() * (rotation_deg * M_PI / 180.0);
  return geometry::se3Exp(x) * trueHandEye();
}

class Scene {
 public:
  explicit Scene(const Pose& T_cam_base_calib = calibratedHandEye())
      : psm_(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")),
        tool_(makeTrackerTool("PSM1", psm_.tool().geometry, T_cam_base_calib)),
        raster_(tool_.parts) {
    std::mt19937 rng(3);
    // A smooth red-brown texture: low-pass noise, so it has gradients of its own.
    cv::Mat noise(576 / 8, 720 / 8, CV_32FC1);
    cv::randn(noise, 0.0, 1.0);
    cv::resize(noise, noise, cv::Size(720, 576), 0, 0, cv::INTER_CUBIC);
    background_ = cv::Mat(576, 720, CV_8UC3);
    for (int y = 0; y < 576; ++y) {
      for (int x = 0; x < 720; ++x) {
        const float n = 20.0F * noise.at<float>(y, x);
        background_.at<cv::Vec3b>(y, x) =
            cv::Vec3b(cv::saturate_cast<uchar>(70 + n), cv::saturate_cast<uchar>(80 + n),
                      cv::saturate_cast<uchar>(170 + n));
      }
    }
  }

  /// Joints at frame k: a slow sweep of the outer joints and the wrist (30 Hz).
  [[nodiscard]] kinematics::PsmJoints joints(int k) const {
    const double t = k / 30.0;
    return {0.10 + 0.04 * std::sin(0.9 * t), 0.02 * std::sin(1.3 * t), 0.16 + 0.01 * std::sin(t),
            0.3 * std::sin(0.7 * t),         0.3 * std::sin(1.1 * t),  0.2 * std::sin(0.8 * t)};
  }
  [[nodiscard]] kinematics::PsmFk fk(int k) const { return psm_.fk(joints(k), 0.3); }

  /// The camera's image of frame k through `T_eye_base` (the true pose for that eye).
  [[nodiscard]] cv::Mat image(const camera::CameraModel& camera, const Pose& T_eye_base,
                              const kinematics::PsmFk& fk, int k) const {
    cv::Mat out = background_.clone();
    const ToolRaster r = raster_.draw(camera, T_eye_base, fk);
    for (int y = 0; y < r.roi.height; ++y) {
      for (int x = 0; x < r.roi.width; ++x) {
        const int label = r.part.at<std::uint8_t>(y, x);
        if (label == 0) continue;
        const bool shaft = tool_.parts[static_cast<std::size_t>(label - 1)].cylinder.has_value();
        const int s = r.shade.at<std::uint8_t>(y, x);
        const auto v = static_cast<uchar>(shaft ? 20 + s / 8 : 90 + s / 2);
        out.at<cv::Vec3b>(y + r.roi.y, x + r.roi.x) = cv::Vec3b(v, v, v);
      }
    }
    cv::GaussianBlur(out, out, cv::Size(3, 3), 0.8);
    cv::Mat noise(out.size(), CV_16SC3);
    cv::randn(noise, 0.0, 4.0 + (k % 3));
    cv::Mat noisy;
    out.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(out, CV_8UC3);
    return out;
  }

  /// Tracks frame k (both eyes); `black` gives black images (an occlusion of the whole view).
  std::vector<ToolTrackResult> track(HandEyeTracker& tracker, int k, bool black = false) const {
    const kinematics::PsmFk f = fk(k);
    const camera::StereoRig rig = testRig();
    cv::Mat left = image(rig.left, trueHandEye(), f, k);
    cv::Mat right = image(rig.right, rig.T_right_left * trueHandEye(), f, k);
    if (black) {
      left.setTo(cv::Scalar::all(0));
      right.setTo(cv::Scalar::all(0));
    }
    const std::vector<ToolObservation> obs{{f}};
    return tracker.track(static_cast<std::int64_t>(k) * 33'333'333, left, right, obs);
  }

  /// Tracks frame k with two trackers on the same images (the same noise, drawn from
  /// `noise_seed`): for the tests that compare two option sets.
  std::pair<ToolTrackResult, ToolTrackResult> trackBoth(HandEyeTracker& a, HandEyeTracker& b, int k,
                                                        std::uint64_t noise_seed) const {
    cv::theRNG().state = noise_seed;
    ToolTrackResult ra = track(a, k)[0];
    cv::theRNG().state = noise_seed;
    return {std::move(ra), track(b, k)[0]};
  }

  /// The tip error (m) of a hand-eye at frame k.
  [[nodiscard]] double tipError(const Pose& T_cam_base, int k) const {
    const Vec3 p = fk(k).T_base_tip().translation();
    return (T_cam_base * p - trueHandEye() * p).norm();
  }

  [[nodiscard]] const TrackerTool& tool() const { return tool_; }

 private:
  kinematics::Psm psm_;
  TrackerTool tool_;
  ToolRasterizer raster_;
  cv::Mat background_;
};

}  // namespace sarpd::tracking::test

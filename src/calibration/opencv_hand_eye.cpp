// cv::calibrateHandEye on the calibration's data (opencv_hand_eye.hpp).

#include <array>
#include <cmath>
#include <utility>

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>

// After Eigen's own headers (OpenCV's utility header needs them first).
#include <opencv2/core/eigen.hpp>

#include <sarpd/calibration/opencv_hand_eye.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::calibration {

using geometry::Pose;

std::vector<OpenCvHandEyeRow> openCvHandEye(const camera::CameraModel& camera,
                                            const BoardMount& design,
                                            std::span<const CaptureObservation> captures,
                                            const HandEyeCalibrationResult& result) {
  std::vector<cv::Mat> R_gripper2base;
  std::vector<cv::Mat> t_gripper2base;
  std::vector<cv::Mat> R_target2cam;
  std::vector<cv::Mat> t_target2cam;
  std::vector<std::size_t> images;
  for (std::size_t j = 0; j < captures.size() && j < result.images.size(); ++j) {
    const ImageReport& report = result.images[j];
    if (!report.used || !report.T_cam_board) continue;
    const Pose T_link_base = captures[j].T_base_link.inverse();
    cv::Mat R;
    cv::Mat t;
    cv::eigen2cv(Eigen::Matrix3d(T_link_base.linear()), R);
    cv::eigen2cv(Eigen::Vector3d(T_link_base.translation()), t);
    R_gripper2base.push_back(R);
    t_gripper2base.push_back(t);
    cv::Mat Rb;
    cv::Mat tb;
    cv::eigen2cv(Eigen::Matrix3d(report.T_cam_board->linear()), Rb);
    cv::eigen2cv(Eigen::Vector3d(report.T_cam_board->translation()), tb);
    R_target2cam.push_back(Rb);
    t_target2cam.push_back(tb);
    images.push_back(j);
  }
  const std::array<std::pair<const char*, cv::HandEyeCalibrationMethod>, 5> methods{{
      {"Tsai", cv::CALIB_HAND_EYE_TSAI},
      {"Park", cv::CALIB_HAND_EYE_PARK},
      {"Horaud", cv::CALIB_HAND_EYE_HORAUD},
      {"Andreff", cv::CALIB_HAND_EYE_ANDREFF},
      {"Daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS},
  }};
  std::vector<OpenCvHandEyeRow> rows;
  for (const auto& [name, method] : methods) {
    OpenCvHandEyeRow row;
    row.method = name;
    cv::Mat R;
    cv::Mat t;
    try {
      cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R, t,
                           method);
    } catch (const cv::Exception& e) {
      row.problem = e.what();
      rows.push_back(row);
      continue;
    }
    Eigen::Matrix3d Re;
    Eigen::Vector3d te;
    cv::cv2eigen(R, Re);
    cv::cv2eigen(t, te);
    if (!Re.allFinite() || !te.allFinite() || !geometry::isRotation(Re, 1e-6)) {
      row.problem = "no finite rotation";
      rows.push_back(row);
      continue;
    }
    Pose T_base_cam = Pose::Identity();
    T_base_cam.linear() = Re;
    T_base_cam.translation() = te;
    row.T_cam_base = T_base_cam.inverse();
    // The mounting this hand-eye implies: the mean board-in-link pose over the images.
    std::vector<geometry::Mat3> rotations;
    Eigen::Vector3d mean_t = Eigen::Vector3d::Zero();
    for (const std::size_t j : images) {
      const Pose T_link_board =
          (row.T_cam_base * captures[j].T_base_link).inverse() * *result.images[j].T_cam_board;
      rotations.push_back(T_link_board.linear());
      mean_t += T_link_board.translation();
    }
    row.T_link_board.linear() = meanRotation(rotations);
    row.T_link_board.translation() =
        mean_t / static_cast<double>(std::max<std::size_t>(1, images.size()));
    double sum = 0.0;
    for (const std::size_t j : images) {
      const double rms =
          reprojectionRms(camera, design.board, design.board.square_m, row.T_cam_base,
                          captures[j].T_base_link, row.T_link_board, result.images[j].corners_px);
      sum += rms * rms;
    }
    row.rms_px = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, images.size())));
    row.ok = true;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace sarpd::calibration

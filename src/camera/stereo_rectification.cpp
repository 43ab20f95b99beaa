// A calibrated rig's rectification (stereo_rectification.hpp).

#include "stereo_rectification.hpp"

#include <Eigen/Core>  // before opencv2/core/eigen.hpp, which needs it
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "calibration_checks.hpp"

namespace sarpd::camera::detail {

namespace {

cv::Mat toCv(const Eigen::MatrixXd& M) {
  cv::Mat m;
  cv::eigen2cv(M, m);
  return m;
}

}  // namespace

StereoRectification rectifyStereo(const StereoRig& rig, double alpha,
                                  const cv::Size& rectified_size) {
  StereoRectification r;
  r.K1 = toCv(rig.left.K.matrix());
  r.K2 = toCv(rig.right.K.matrix());
  r.D1 = toCv(coefficientsToWrite(rig.left.D));
  r.D2 = toCv(coefficientsToWrite(rig.right.D));
  const cv::Mat R = toCv(rig.T_right_left.linear());
  const cv::Mat T = toCv(rig.T_right_left.translation());
  cv::stereoRectify(r.K1, r.D1, r.K2, r.D2, cv::Size(rig.left.width, rig.left.height), R, T, r.R1,
                    r.R2, r.P1, r.P2, r.Q, cv::CALIB_ZERO_DISPARITY, alpha, rectified_size);
  return r;
}

}  // namespace sarpd::camera::detail

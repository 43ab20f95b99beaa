# The tracking module (issue 6): on-line hand-eye correction. So far: the EKF on the hand-eye and
# the LINE-2D template matching of keypoints.
sarpd_add_module(tracking
  SOURCES hand_eye_ekf.cpp gradient_orientations.cpp gradient_template.cpp template_match.cpp
  PUBLIC_DEPS sarpd::camera sarpd::geometry sarpd::common Eigen3::Eigen opencv_core
  PRIVATE_DEPS fmt::fmt opencv_imgproc)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(tracking_test SOURCES hand_eye_ekf_test.cpp gradient_template_test.cpp
                 DEPS sarpd::tracking sarpd::testing opencv_imgproc)
endif()

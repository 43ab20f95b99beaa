# The tracking module (issue 6): on-line hand-eye correction. So far: the EKF on the hand-eye.
sarpd_add_module(tracking
  SOURCES hand_eye_ekf.cpp
  PUBLIC_DEPS sarpd::camera sarpd::geometry sarpd::common Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(tracking_test SOURCES hand_eye_ekf_test.cpp DEPS sarpd::tracking sarpd::testing)
endif()

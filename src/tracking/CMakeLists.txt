# The tracking module (issue 6): on-line hand-eye correction. So far: the EKF on the hand-eye, the
# geometric context of the template matches, and the PnP (re)initialisation.
sarpd_add_module(tracking
  SOURCES hand_eye_ekf.cpp geometric_context.cpp pnp_initializer.cpp
  PUBLIC_DEPS sarpd::camera sarpd::geometry sarpd::common Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt opencv_core opencv_calib3d)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(tracking_test
    SOURCES hand_eye_ekf_test.cpp geometric_context_test.cpp pnp_initializer_test.cpp
    DEPS sarpd::tracking sarpd::testing)
endif()

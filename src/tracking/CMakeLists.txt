# The tracking module (issue 6): on-line hand-eye correction from part templates and an EKF.
sarpd_add_module(tracking
  SOURCES hand_eye_ekf.cpp tool_raster.cpp gradient_orientations.cpp gradient_template.cpp
          template_match.cpp geometric_context.cpp pnp_initializer.cpp tracker_tool.cpp
          tool_acquisition.cpp hand_eye_window.cpp
          hand_eye_tracker.cpp tracker_acquisition.cpp tracker_templates.cpp tracker_matching.cpp
          tracker_context.cpp tracker_ekf_update.cpp tracker_window.cpp tracker_status.cpp
          tracker_silhouette_check.cpp
          acquisition_choice.cpp
  PUBLIC_DEPS sarpd::camera sarpd::geometry sarpd::kinematics sarpd::render sarpd::common
              Eigen3::Eigen opencv_core
  PRIVATE_DEPS fmt::fmt opencv_imgproc opencv_calib3d)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(tracking_test HEAVY
    SOURCES hand_eye_ekf_test.cpp hand_eye_window_test.cpp tool_raster_test.cpp gradient_template_test.cpp
            tool_acquisition_test.cpp acquisition_choice_test.cpp
            geometric_context_test.cpp pnp_initializer_test.cpp hand_eye_tracker_test.cpp
    DEPS sarpd::tracking sarpd::testing opencv_imgproc)
  sarpd_gcc_sanitizer_false_positives(pnp_initializer_test.cpp)  # cmake/Sanitizers.cmake
endif()

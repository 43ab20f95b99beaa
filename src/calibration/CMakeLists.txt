# The calibration module (issue 7): the checkerboard, the hand-eye capture format, the hand-eye
# calibration of eq. 9-10 on Ceres with OpenCV's methods beside it, the hand-eye file.
find_package(Ceres 2.1 REQUIRED)
sarpd_add_module(calibration
  SOURCES checkerboard.cpp capture_set.cpp board_reprojection_cost.cpp hand_eye_calibration.cpp
          opencv_hand_eye.cpp hand_eye_file.cpp capture_planner.cpp
          stereo_calibration.cpp view_rejection.cpp
  PUBLIC_DEPS sarpd::camera sarpd::kinematics sarpd::geometry sarpd::common Eigen3::Eigen
              opencv_core
  PRIVATE_DEPS sarpd::json_fields Ceres::ceres opencv_calib3d opencv_imgproc yaml-cpp fmt::fmt)
sarpd_gcc_sanitizer_false_positives(checkerboard.cpp)  # std::regex: cmake/Sanitizers.cmake

if(SARPD_BUILD_TESTS)
  sarpd_add_test(calibration_test
    SOURCES checkerboard_test.cpp capture_set_test.cpp board_reprojection_cost_test.cpp
            hand_eye_calibration_test.cpp hand_eye_file_test.cpp stereo_calibration_test.cpp
    DEPS sarpd::calibration sarpd::kinematics sarpd::testing Ceres::ceres nlohmann_json::nlohmann_json fmt::fmt
         opencv_core opencv_imgproc
         opencv_calib3d)
  target_include_directories(calibration_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
endif()

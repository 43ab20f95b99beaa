sarpd_add_module(camera
  SOURCES camera_model.cpp stereo_rig.cpp distortion_maps.cpp calibration_checks.cpp
          camera_info.cpp camera_info_yaml.cpp opencv_stereo_file.cpp stereo_depth.cpp
          stereo_rectification.cpp
  PUBLIC_DEPS sarpd::geometry sarpd::common opencv_core opencv_imgproc opencv_calib3d
  PRIVATE_DEPS sarpd::file_storage yaml-cpp fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(camera_test
    SOURCES camera_model_test.cpp stereo_rig_test.cpp distortion_maps_test.cpp
            camera_info_test.cpp camera_info_yaml_test.cpp opencv_stereo_file_test.cpp
            stereo_depth_test.cpp
    DEPS sarpd::camera sarpd::geometry sarpd::testing_stereo opencv_core opencv_imgproc
         opencv_calib3d)
endif()

# Modified-DH chains, dVRK arm and tool definitions (built in, or read from dVRK's JSON), PSM
# forward and inverse kinematics, tool geometry and keypoints.
sarpd_add_module(kinematics
  SOURCES dh.cpp psm_frames.cpp psm.cpp ecm.cpp ecm_camera.cpp joint_check.cpp builtin.cpp ik.cpp dvrk_json.cpp tool_geometry.cpp
          tool_track_config.cpp tool_placement.cpp
  PUBLIC_DEPS sarpd::geometry sarpd::common
  PRIVATE_DEPS sarpd::file_storage nlohmann_json::nlohmann_json fmt::fmt opencv_core)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(kinematics_test HEAVY
    SOURCES dh_test.cpp psm_test.cpp ecm_test.cpp ecm_camera_test.cpp builtin_test.cpp ik_test.cpp dvrk_json_test.cpp
            tool_geometry_test.cpp tool_track_config_test.cpp tool_placement_test.cpp
    DEPS sarpd::kinematics sarpd::geometry opencv_core fmt::fmt)
endif()

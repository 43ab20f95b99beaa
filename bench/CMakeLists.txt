# Google Benchmark programs. Speed targets are checked here, never in unit tests.
#   build/release/sarpd-bench-kinematics   FK and IK per call
add_executable(sarpd-bench-kinematics kinematics_bench.cpp)
target_link_libraries(sarpd-bench-kinematics PRIVATE sarpd::kinematics benchmark::benchmark
                                                     benchmark::benchmark_main)
set_target_properties(sarpd-bench-kinematics PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-kinematics)

#   build/release/sarpd-bench-teleop       one 1 kHz console cycle for two arms
add_executable(sarpd-bench-teleop teleop_bench.cpp)
target_link_libraries(sarpd-bench-teleop PRIVATE sarpd::teleop benchmark::benchmark
                                                 benchmark::benchmark_main)
set_target_properties(sarpd-bench-teleop PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-teleop)

#   build/release/sarpd-bench-camera       projection with Jacobians, distortion maps
add_executable(sarpd-bench-camera camera_bench.cpp)
target_link_libraries(sarpd-bench-camera PRIVATE sarpd::camera benchmark::benchmark
                                                 benchmark::benchmark_main)
set_target_properties(sarpd-bench-camera PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-camera)

#   build/release/sarpd-bench-line2d       keypoint template matching: ours against cv::linemod
#   (OpenCV contrib's rgbd module, in Debian's libopencv-contrib-dev, which libopencv-dev pulls in;
#   skipped when it is missing)
find_package(OpenCV QUIET COMPONENTS rgbd)
if(TARGET opencv_rgbd)
  add_executable(sarpd-bench-line2d line2d_bench.cpp)
  target_link_libraries(sarpd-bench-line2d PRIVATE sarpd::tracking opencv_rgbd opencv_imgproc
                                                   benchmark::benchmark benchmark::benchmark_main)
  set_target_properties(sarpd-bench-line2d PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      "${PROJECT_BINARY_DIR}")
  sarpd_set_warnings(sarpd-bench-line2d)
else()
  message(STATUS "sarpd: opencv_rgbd not found, sarpd-bench-line2d is not built")
endif()

#   build/release/sarpd-bench-window       the tracker's window solve over 10 and 50 frames
add_executable(sarpd-bench-window hand_eye_window_bench.cpp)
target_link_libraries(sarpd-bench-window PRIVATE sarpd::tracking benchmark::benchmark
                                                 benchmark::benchmark_main)
set_target_properties(sarpd-bench-window PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-window)

#   build/release/sarpd-bench-acquisition  the tracker's search for a tool the keypoints miss
add_executable(sarpd-bench-acquisition tool_acquisition_bench.cpp)
target_link_libraries(sarpd-bench-acquisition PRIVATE sarpd::tracking sarpd::kinematics
                                                      benchmark::benchmark benchmark::benchmark_main)
# The tracker tests' synthetic scene (a header of src/tracking, shared, not copied).
target_include_directories(sarpd-bench-acquisition PRIVATE "${PROJECT_SOURCE_DIR}/src/tracking")
set_target_properties(sarpd-bench-acquisition PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                         "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-acquisition)

#   build/release/sarpd-bench-sim          the simulator's camera frame and its image effects
add_executable(sarpd-bench-sim sim_frame_bench.cpp)
target_link_libraries(sarpd-bench-sim PRIVATE sarpd::sim_pipeline sarpd::sim sarpd::render
                                              sarpd::camera opencv_core benchmark::benchmark
                                              benchmark::benchmark_main)
set_target_properties(sarpd-bench-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-sim)

#   build/release/sarpd-bench-file-storage  opening an OpenCV file with its trial parse, and without
add_executable(sarpd-bench-file-storage file_storage_bench.cpp)
target_link_libraries(sarpd-bench-file-storage PRIVATE sarpd::file_storage sarpd::common
                                                       opencv_core benchmark::benchmark
                                                       benchmark::benchmark_main)
set_target_properties(sarpd-bench-file-storage PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                          "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-file-storage)

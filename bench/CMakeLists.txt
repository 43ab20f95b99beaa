# Google Benchmark programs. Speed targets are checked here, never in unit tests.
#   build/release/sarpd-bench-kinematics   FK and IK per call
add_executable(sarpd-bench-kinematics kinematics_bench.cpp)
target_link_libraries(sarpd-bench-kinematics PRIVATE sarpd::kinematics benchmark::benchmark
                                                     benchmark::benchmark_main)
set_target_properties(sarpd-bench-kinematics PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd-bench-kinematics)

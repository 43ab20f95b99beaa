cmake_minimum_required(VERSION 3.25)
project(sarpd VERSION 0.1.0 DESCRIPTION "Stereoscopic AR predictive display for delayed teleoperation"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SARPD_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SARPD_BUILD_TESTS "Build the unit and integration tests" ON)
option(SARPD_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SarpdTargets)

# Every dependency comes from Debian 12 (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
if(SARPD_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(SARPD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Data shipped with the repository (the recorded da Vinci calibration and kinematics, BSD-3).
set(SARPD_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

add_subdirectory(src/common)
add_subdirectory(src/geometry)
add_subdirectory(src/camera)
add_subdirectory(src/kinematics)
add_subdirectory(src/teleop)
add_subdirectory(src/render)

if(SARPD_BUILD_TESTS)
  add_subdirectory(testing)
endif()
add_subdirectory(src/apps)
if(SARPD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SARPD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

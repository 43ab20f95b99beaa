# Fuzz targets for every parser and validator of outside input (issue 10, docs/hardening.md).
# Each <name>_fuzz.cpp defines libFuzzer's LLVMFuzzerTestOneInput; corpus/<name>/ holds its seeds.
#   fuzz preset (clang, SARPD_BUILD_FUZZERS): fuzz_<name> is a libFuzzer program
#                                              (scripts/fuzz.sh runs them).
#   other builds with tests:                  fuzz_<name> replays its corpus once, as the CTest
#                                              fuzz.<name>.corpus, so every seed and every crash
#                                              found and fixed stays a regression test.
add_library(sarpd_fuzz_support STATIC support/fuzz_support.cpp)
target_include_directories(sarpd_fuzz_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sarpd_fuzz_support PUBLIC sarpd::common)
target_compile_definitions(sarpd_fuzz_support PRIVATE
                           SARPD_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
sarpd_set_warnings(sarpd_fuzz_support)

function(sarpd_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target fuzz_${name})
  if(SARPD_BUILD_FUZZERS)
    add_executable(${target} ${ARG_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${ARG_SOURCES} support/replay_main.cpp)
    add_test(NAME fuzz.${name}.corpus
             COMMAND ${target} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
    set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} sarpd_fuzz_support)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  sarpd_set_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY SARPD_FUZZERS ${name})
endfunction()

sarpd_add_fuzzer(camera_info_yaml SOURCES camera_info_yaml_fuzz.cpp DEPS sarpd::camera)
sarpd_add_fuzzer(opencv_calibration SOURCES opencv_calibration_fuzz.cpp DEPS sarpd::camera)
sarpd_add_fuzzer(hand_eye_yaml SOURCES hand_eye_yaml_fuzz.cpp DEPS sarpd::calibration)
sarpd_add_fuzzer(dvrk_json SOURCES dvrk_json_fuzz.cpp DEPS sarpd::kinematics)
sarpd_add_fuzzer(tooltrack_files SOURCES tooltrack_files_fuzz.cpp
                 DEPS sarpd::kinematics sarpd::sim)
sarpd_add_fuzzer(dataset_index SOURCES dataset_index_fuzz.cpp DEPS sarpd::sim_pipeline)
sarpd_add_fuzzer(capture_index SOURCES capture_index_fuzz.cpp DEPS sarpd::calibration)
sarpd_add_fuzzer(trials_csv SOURCES trials_csv_fuzz.cpp DEPS sarpd::study)

# The checks on incoming ROS messages: with the ROS adapter's library where it is built, else
# (the fuzz preset builds without the nodes) its two ROS-message sources on Debian's ROS headers.
if(TARGET sarpd_ros)
  sarpd_add_fuzzer(ros_inputs SOURCES ros_inputs_fuzz.cpp DEPS sarpd::ros)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SARPD_FUZZ_ROS1 IMPORTED_TARGET roscpp_serialization rostime std_msgs
                    sensor_msgs geometry_msgs)
  if(SARPD_FUZZ_ROS1_FOUND)
    sarpd_add_fuzzer(ros_inputs
      SOURCES ros_inputs_fuzz.cpp "${PROJECT_SOURCE_DIR}/src/ros/conversions.cpp"
              "${PROJECT_SOURCE_DIR}/src/ros/frame_assembler.cpp"
      DEPS sarpd::console sarpd::camera sarpd::kinematics sarpd::teleop PkgConfig::SARPD_FUZZ_ROS1
           fmt::fmt
           opencv_imgproc)
    target_compile_options(fuzz_ros_inputs PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
    # dVRK's operating state, which sarpd generates (src/ros does it for the other builds).
    include("${PROJECT_SOURCE_DIR}/cmake/SarpdCrtkMsgs.cmake")
    sarpd_crtk_msgs(sarpd_fuzz_crtk_msgs "${CMAKE_CURRENT_BINARY_DIR}/generated")
    add_dependencies(fuzz_ros_inputs sarpd_fuzz_crtk_msgs)
    target_include_directories(fuzz_ros_inputs SYSTEM PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
  else()
    message(WARNING "fuzz: Debian's ROS 1 headers not found: no fuzz_ros_inputs")
  endif()
endif()

# The list scripts/fuzz.sh runs.
get_property(SARPD_FUZZER_NAMES GLOBAL PROPERTY SARPD_FUZZERS)
string(REPLACE ";" "\n" SARPD_FUZZER_LINES "${SARPD_FUZZER_NAMES}")
file(WRITE "${PROJECT_BINARY_DIR}/fuzz/targets.txt" "${SARPD_FUZZER_LINES}\n")

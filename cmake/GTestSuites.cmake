# One CTest test per GoogleTest suite (every TEST(Suite, ...) of a binary in one process), found
# after each build of the binary like gtest_discover_tests, which makes one per test. Why: a test
# process's start (the dynamic loader with OpenCV, ROS, Ceres and Assimp, then the sanitizer's
# runtime) costs more than most of sarpd's tests, and CI runs about 600 of them under ASan on two
# cores (docs/hardening.md, "CI's time").
#
#   sarpd_discover_test_suites(TARGET PREFIX <prefix> [PROPERTIES <name> <value> ...])
#
# A suite's test is named <prefix><Suite> and runs `TARGET --gtest_filter=<Suite>.*` in this
# directory's build folder, with the label `unit` and PROPERTIES.

set(SARPD_GTEST_SUITES_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/gtest_suites_list.cmake")

function(sarpd_discover_test_suites target)
  cmake_parse_arguments(ARG "" "PREFIX" "PROPERTIES" ${ARGN})
  set(ctest_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites_include.cmake")
  string(REPLACE ";" "|" properties "${ARG_PROPERTIES}")
  add_custom_command(
    TARGET ${target} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" "-DTEST_EXECUTABLE=$<TARGET_FILE:${target}>"
            "-DTEST_PREFIX=${ARG_PREFIX}" "-DCTEST_FILE=${ctest_file}"
            "-DWORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}" "-DEXTRA_PROPERTIES=${properties}"
            -P "${SARPD_GTEST_SUITES_SCRIPT}"
    BYPRODUCTS "${ctest_file}"
    VERBATIM)
  # A binary a preset does not build (tsan builds only the threaded ones) gets a test that says
  # so, as gtest_discover_tests does.
  file(WRITE "${include_file}"
       "if(EXISTS [==[${ctest_file}]==])\n"
       "  include([==[${ctest_file}]==])\n"
       "else()\n"
       "  add_test([==[${target}_NOT_BUILT]==] [==[${target}_NOT_BUILT]==])\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()

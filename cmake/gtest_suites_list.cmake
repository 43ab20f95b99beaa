# cmake -P script of sarpd_discover_test_suites (GTestSuites.cmake): lists the tests of
# TEST_EXECUTABLE and writes CTEST_FILE, one add_test per suite.
#   TEST_EXECUTABLE, TEST_PREFIX, CTEST_FILE, WORKING_DIR; EXTRA_PROPERTIES: name|value|...
execute_process(
  COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
  WORKING_DIRECTORY "${WORKING_DIR}"
  OUTPUT_VARIABLE listing
  ERROR_VARIABLE errors
  RESULT_VARIABLE rc
  TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${rc}):\n${listing}${errors}")
endif()

string(REPLACE "|" ";" properties "${EXTRA_PROPERTIES}")
set(script "# Written by cmake/gtest_suites_list.cmake from ${TEST_EXECUTABLE} --gtest_list_tests\n")
set(suites 0)
string(REPLACE "\n" ";" lines "${listing}")
foreach(line IN LISTS lines)
  # A suite is a line at the left margin ending in '.', with a comment for typed suites
  # ("Suite/0.  # TypeParam = int"); its tests are indented below it.
  string(REGEX REPLACE "#.*" "" line "${line}")
  string(STRIP "${line}" stripped)
  if(line MATCHES "^[^ ]" AND stripped MATCHES "^(.+)\\.$")
    set(suite "${CMAKE_MATCH_1}")
    if(suite MATCHES "^DISABLED_")
      continue()
    endif()
    set(name "${TEST_PREFIX}${suite}")
    string(APPEND script
           "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${suite}.*]==])\n"
           "set_tests_properties([==[${name}]==] PROPERTIES WORKING_DIRECTORY [==[${WORKING_DIR}]==]"
           " LABELS unit")
    foreach(p IN LISTS properties)
      string(APPEND script " [==[${p}]==]")
    endforeach()
    string(APPEND script ")\n")
    math(EXPR suites "${suites} + 1")
  endif()
endforeach()
if(suites EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} lists no test suite:\n${listing}")
endif()
file(WRITE "${CTEST_FILE}" "${script}")

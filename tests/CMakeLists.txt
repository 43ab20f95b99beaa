# Integration tests: the `sarpd` program run as a user would, through CTest.
# Each CLI test is a shell script: tests/cli/<name>.sh <path-to-sarpd> <data-dir>.
file(GLOB SARPD_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
foreach(script IN LISTS SARPD_CLI_TESTS)
  get_filename_component(test_name "${script}" NAME_WE)
  add_test(NAME cli.${test_name}
           COMMAND bash "${script}" "$<TARGET_FILE:sarpd>" "${SARPD_DATA_DIR}")
  set_tests_properties(cli.${test_name} PROPERTIES LABELS integration)
endforeach()

# Lint: formatting is checked like any other test.
add_test(NAME lint.clang_format COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_format.sh"
                                        "${PROJECT_SOURCE_DIR}")
set_tests_properties(lint.clang_format PROPERTIES LABELS lint)

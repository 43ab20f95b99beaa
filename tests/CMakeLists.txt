# Integration tests: the `sarpd` program run as a user would, through CTest.
# Each CLI test is a shell script: tests/cli/<name>.sh <path-to-sarpd> <data-dir>.
file(GLOB SARPD_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh")
foreach(script IN LISTS SARPD_CLI_TESTS)
  get_filename_component(test_name "${script}" NAME_WE)
  add_test(NAME cli.${test_name}
           COMMAND bash "${script}" "$<TARGET_FILE:sarpd>" "${SARPD_DATA_DIR}")
  # The slowest tests (minutes under ASan): first in line, so that both cores stay busy to the
  # end (CTest starts the highest COST first when it has no timings of its own yet).
  set_tests_properties(cli.${test_name} PROPERTIES LABELS integration COST 1000)
endforeach()

# cmake --install and the Debian package (make package), run as a user would.
add_test(NAME install.install_and_package
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_package.sh"
                 "${PROJECT_BINARY_DIR}")
set_tests_properties(install.install_and_package PROPERTIES LABELS integration COST 500)

# The sanitizer set-up's own checks (asan build only).
add_subdirectory(sanitizers)

# Lint: formatting is checked like any other test.
add_test(NAME lint.clang_format COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_format.sh"
                                        "${PROJECT_SOURCE_DIR}")
set_tests_properties(lint.clang_format PROPERTIES LABELS lint)
add_test(NAME lint.module_rule COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/lint/module_rule.sh"
                                       "${PROJECT_SOURCE_DIR}")
set_tests_properties(lint.module_rule PROPERTIES LABELS lint)
add_test(NAME lint.docs_stand_alone
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/lint/docs_stand_alone.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(lint.docs_stand_alone PROPERTIES LABELS lint)

# The viewer in a real window under Xvfb, driven by X key events from xdotool (issue 9). Both
# come from scripts/install-deps.sh; the test fails, never skips, where they are missing.
add_test(NAME viewer.view_under_xvfb
         COMMAND xvfb-run -a -s "-screen 0 1920x1080x24" python3
                 "${CMAKE_CURRENT_SOURCE_DIR}/viewer/view_under_xvfb.py" "$<TARGET_FILE:sarpd>")
set_tests_properties(viewer.view_under_xvfb PROPERTIES LABELS integration TIMEOUT 300)

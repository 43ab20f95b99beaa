# Helpers that give every sarpd target the same shape:
#   sarpd_add_module(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)  -> sarpd_<name>, alias sarpd::<name>
#   sarpd_add_test(NAME [HEAVY] SOURCES ... DEPS ... [PROPERTIES ...])   -> a GoogleTest binary in CTest,
#                                                                           one test per suite
#     HEAVY: the test's own sources do heavy work (draw images, run Eigen's solvers), so they keep
#     the libraries' optimisation in the address build (sarpd_sanitizer_test_sources)
# Public headers live in include/sarpd/<module>/, sources and their *_test.cpp in src/<module>/.

function(sarpd_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
                                           -Woverloaded-virtual)
  # Not -Wnull-dereference: GCC 12 reports false positives in std::vector at -O2 and above.
  if(SARPD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(sarpd_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sarpd_${name} ${ARG_SOURCES})
  add_library(sarpd::${name} ALIAS sarpd_${name})
  target_include_directories(sarpd_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sarpd_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_features(sarpd_${name} PUBLIC cxx_std_20)
  sarpd_set_warnings(sarpd_${name})
  # The library installs with its headers (cmake/Install.cmake): lib/libsarpd_<name>.a, when it
  # was built (`make demo` builds only the program: its tree installs without the libraries).
  install(TARGETS sarpd_${name} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sarpd
          OPTIONAL)
endfunction()

function(sarpd_add_test name)
  cmake_parse_arguments(ARG "HEAVY" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} sarpd::testing GTest::gtest GTest::gmock
                                        sarpd::test_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  sarpd_set_warnings(${name})
  sarpd_tsan_serial_opencv(${name})
  if(NOT ARG_HEAVY)
    sarpd_sanitizer_test_sources(${name})
  endif()
  sarpd_discover_test_suites(${name} PREFIX "${name}." PROPERTIES ${ARG_PROPERTIES})
endfunction()

# Sanitizer and fuzzing builds (issue 10), chosen by SARPD_SANITIZE:
#   address   AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer comes with ASan)
#   thread    ThreadSanitizer
#   fuzz      clang only: ASan + UBSan + libFuzzer's coverage on every target; the fuzz/ targets
#             link libFuzzer's main. Built only with SARPD_BUILD_FUZZERS.
# The flags apply to every target of the project, so that a library and the test calling it are
# instrumented alike. -O1 keeps stack traces exact and the tests fast enough; -g1 gives line numbers
# in the reports at a third of the compile time of -g. Any undefined behaviour stops the program
# (-fno-sanitize-recover), so a test cannot pass over one.
set(SARPD_SANITIZE "" CACHE STRING "Sanitizer build: '', address, thread or fuzz (docs/hardening.md)")
set_property(CACHE SARPD_SANITIZE PROPERTY STRINGS "" address thread fuzz)

# GCC's manual, on -fsanitize: "sanitizers tend to increase the rate of false positive warnings,
# most notably those around -Wmaybe-uninitialized". GCC 12 reports such warnings, in sanitizer
# builds only, inside libstdc++'s std::regex (std::function copied in regex_automaton.h) and in
# Eigen's copy of a std::optional<Vec2>; not in sarpd's own code. The files named here compile
# without that one warning in the GCC sanitizer builds; every other build keeps it.
function(sarpd_gcc_sanitizer_false_positives)
  if(NOT SARPD_SANITIZE STREQUAL "" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
endfunction()

# ThreadSanitizer cannot see TBB's synchronisation, and Debian's OpenCV runs cv::parallel_for_ on
# TBB: in the thread build, the programs make OpenCV run its parallel bodies in the calling thread
# (tests/sanitizers/tsan_serial_opencv.cpp). Every other build leaves OpenCV as it is.
function(sarpd_tsan_serial_opencv target)
  if(SARPD_SANITIZE STREQUAL "thread")
    target_sources(${target} PRIVATE "${PROJECT_SOURCE_DIR}/tests/sanitizers/tsan_serial_opencv.cpp")
    target_link_libraries(${target} PRIVATE opencv_core)
  endif()
endfunction()

# In the address build a test program's own sources compile at -O0: their work is in the
# libraries, which stay at -O1, and test sources were 37 % of that build's compile time, which
# -O0 about halves (docs/hardening.md). A test marked HEAVY (sarpd_add_test) keeps -O1: its own
# sources draw images or run Eigen's solvers. Other builds compile them as everything else.
function(sarpd_sanitizer_test_sources target)
  if(SARPD_SANITIZE STREQUAL "address")
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

if(SARPD_SANITIZE STREQUAL "")
  return()
endif()

set(_sarpd_san_common -O1 -g1 -fno-omit-frame-pointer)
if(SARPD_SANITIZE STREQUAL "address")
  set(_sarpd_san_flags -fsanitize=address,undefined -fno-sanitize-recover=all)
elseif(SARPD_SANITIZE STREQUAL "thread")
  set(_sarpd_san_flags -fsanitize=thread)
elseif(SARPD_SANITIZE STREQUAL "fuzz")
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SARPD_SANITIZE=fuzz needs clang (libFuzzer); CMAKE_CXX_COMPILER is "
                        "${CMAKE_CXX_COMPILER_ID}. The 'fuzz' preset sets it.")
  endif()
  set(_sarpd_san_flags -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all)
else()
  message(FATAL_ERROR "SARPD_SANITIZE must be '', address, thread or fuzz; got '${SARPD_SANITIZE}'")
endif()

add_compile_options(${_sarpd_san_common} ${_sarpd_san_flags})
# fuzzer-no-link is a compile-time flag; the link takes the runtimes of the others.
list(REMOVE_ITEM _sarpd_san_flags -fsanitize=address,undefined,fuzzer-no-link)
if(SARPD_SANITIZE STREQUAL "fuzz")
  list(APPEND _sarpd_san_flags -fsanitize=address,undefined)
endif()
add_link_options(${_sarpd_san_flags})


# Checks of the sanitizer set-up itself (docs/hardening.md), in the asan build only.
if(NOT SARPD_SANITIZE STREQUAL "address")
  return()
endif()

# LeakSanitizer's exit check with a dynamic TLS block 16 bytes into a page: without
# intercept_tls_get_addr=0 (the asan test preset) GCC 12's tracer crashes (lsan_dynamic_tls.cpp).
add_library(sarpd_test_dynamic_tls_block MODULE dynamic_tls_block.cpp)
add_executable(sarpd_lsan_dynamic_tls lsan_dynamic_tls.cpp)
target_link_libraries(sarpd_lsan_dynamic_tls PRIVATE ${CMAKE_DL_LIBS})
sarpd_set_warnings(sarpd_test_dynamic_tls_block)
sarpd_set_warnings(sarpd_lsan_dynamic_tls)
add_test(NAME sanitizers.lsan_dynamic_tls
         COMMAND sarpd_lsan_dynamic_tls $<TARGET_FILE:sarpd_test_dynamic_tls_block>)
set_tests_properties(sanitizers.lsan_dynamic_tls PROPERTIES LABELS unit)

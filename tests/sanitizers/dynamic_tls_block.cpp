// A shared module with 32 bytes of thread-local storage, for lsan_dynamic_tls.cpp. Loaded with
// dlopen, so its block is dynamic TLS: glibc allocates it with malloc on the thread's first use,
// through __tls_get_addr, as it does for Mesa's DRI driver (swrast_dri.so has 32 bytes of TLS too).

extern "C" {

// NOLINTNEXTLINE(cppcoreguidelines-avoid-non-const-global-variables): the TLS under test.
thread_local void* sarpd_test_tls_block[4];  // 32 bytes

void** sarpd_test_tls_block_address() {
  return sarpd_test_tls_block;
}

}  // extern "C"

# sarpd's programs allocate through jemalloc (Debian's libjemalloc-dev), not glibc's malloc: the
# real-time demo's threads pass camera frames to each other while they allocate and free many
# short-lived image buffers, and glibc's per-thread arenas grew from that by fragmentation (the
# resident memory rose about 1 MiB a minute in 10-minute soaks while the memory in use stayed
# flat; docs/hardening.md, "Soak", has the runs and the alternatives tried). jemalloc keeps size
# classes apart and returns unused pages after a delay. The sanitizer builds keep their own
# allocators; the tests and benchmarks keep glibc's.
#   sarpd_use_program_allocator(TARGET)   for an executable that runs for long (sarpd, the nodes)
option(SARPD_JEMALLOC "Link sarpd's programs with jemalloc (not in sanitizer builds)" ON)

if(SARPD_JEMALLOC AND SARPD_SANITIZE STREQUAL "")
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
endif()

function(sarpd_use_program_allocator target)
  if(SARPD_JEMALLOC AND SARPD_SANITIZE STREQUAL "")
    target_link_libraries(${target} PRIVATE PkgConfig::JEMALLOC)
  endif()
endfunction()

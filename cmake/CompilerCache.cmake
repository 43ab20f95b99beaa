# ccache, where installed (scripts/install-deps.sh installs it), so that CI's clean clones reuse
# the objects of the last build (issue 10: three instrumented builds must fit CI's 30 minutes).
# CCACHE_BASEDIR makes the cache key independent of where the clone lives, and CCACHE_NOHASHDIR
# keeps the build directory out of the key of -g objects; both only widen hits between clones of
# the same sources. SARPD_CCACHE=OFF turns it off.
option(SARPD_CCACHE "Compile through ccache when it is installed" ON)
if(NOT SARPD_CCACHE OR CMAKE_CXX_COMPILER_LAUNCHER)
  return()
endif()
find_program(SARPD_CCACHE_PROGRAM ccache)
if(SARPD_CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${SARPD_CCACHE_PROGRAM})
endif()

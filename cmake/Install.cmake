# What `cmake --install build/release --prefix PREFIX` puts where, and the Debian package CPack
# makes of it (`make package`, docs/install.md). An installed program finds its data in
# PREFIX/share/sarpd/data (common/data_dir.hpp); its shaders are built into it.
#   bin/sarpd                          the program
#   share/sarpd/ros/sarpd/             the ROS 1 package: bin/sarpd_<node>, launch/, package.xml
#                                      (src/ros/CMakeLists.txt installs it)
#   lib/libsarpd_<module>.a            the libraries (sarpd_add_module installs each)
#   include/sarpd/<module>/            their public headers
#   share/sarpd/data/                  the shipped data: the da Vinci recording, dVRK's files
#   share/doc/sarpd/                   README.md, THIRD_PARTY.md, copyright (LICENSE)

install(TARGETS sarpd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sarpd)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/sarpd" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT sarpd)
install(DIRECTORY "${SARPD_DATA_DIR}/" DESTINATION ${CMAKE_INSTALL_DATADIR}/sarpd/data
        COMPONENT sarpd)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/THIRD_PARTY.md"
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT sarpd)
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME copyright COMPONENT sarpd)
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "sarpd")
set(CPACK_PACKAGE_VENDOR "sarpd developers")
set(CPACK_PACKAGE_CONTACT "sarpd developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
# The Depends line from the programs' shared libraries (dpkg-shlibdeps, of build-essential's
# dpkg-dev), so that apt installs what they link.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# And what they load at run time without linking it: PLplot's PNG driver (the report's plots) and
# Mesa's EGL and OpenGL (the renderer, headless or in a window).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "plplot-driver-cairo, libegl1, libegl-mesa0, libgl1-mesa-dri")
include(CPack)

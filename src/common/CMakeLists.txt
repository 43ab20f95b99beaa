sarpd_add_module(common
  SOURCES error.cpp inside_folder.cpp data_dir.cpp child_process_call.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
# The source tree's data/ folder, in this one file only (common/data_dir.hpp says why).
set_source_files_properties(data_dir.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SARPD_DATA_DIR=\"${SARPD_DATA_DIR}\"")

if(SARPD_BUILD_TESTS)
  sarpd_add_test(common_test SOURCES error_test.cpp inside_folder_test.cpp data_dir_test.cpp
                                     child_process_call_test.cpp
                 DEPS sarpd::common)
endif()

# OpenCV FileStorage opening, apart from sarpd::common so that only its users link OpenCV.
sarpd_add_module(file_storage
  SOURCES file_storage.cpp
  PUBLIC_DEPS sarpd::common opencv_core
  PRIVATE_DEPS fmt::fmt)
if(SARPD_BUILD_TESTS)
  sarpd_add_test(file_storage_test SOURCES file_storage_test.cpp DEPS sarpd::file_storage fmt::fmt)
endif()

# The JSON vocabulary of sarpd's files (poses, joints, stamps; errors naming file and field).
sarpd_add_module(json_fields
  SOURCES json_fields.cpp
  PUBLIC_DEPS sarpd::common Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)

# Plots into memory through PLplot (the demo's report, the study's box plots), under one lock.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
sarpd_add_module(plplot_page
  SOURCES plplot_page.cpp
  PUBLIC_DEPS sarpd::common opencv_core
  PRIVATE_DEPS PkgConfig::PLPLOT opencv_imgproc fmt::fmt)

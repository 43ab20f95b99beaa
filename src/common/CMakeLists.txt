sarpd_add_module(common
  SOURCES error.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(common_test SOURCES error_test.cpp DEPS sarpd::common)
endif()

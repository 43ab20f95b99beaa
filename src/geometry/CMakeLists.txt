sarpd_add_module(geometry
  SOURCES so3.cpp se3.cpp rotation.cpp hand_eye_filter.cpp cylinder_silhouette.cpp
  PUBLIC_DEPS sarpd::common Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(geometry_test
    SOURCES so3_test.cpp se3_test.cpp rotation_test.cpp hand_eye_filter_test.cpp
            cylinder_silhouette_test.cpp
    DEPS sarpd::geometry)
endif()

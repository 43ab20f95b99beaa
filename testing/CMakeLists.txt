# Test-only helpers shared by every module's tests (never linked into the library or apps).
add_library(sarpd_testing STATIC src/jacobian_check.cpp)
add_library(sarpd::testing ALIAS sarpd_testing)
target_include_directories(sarpd_testing PUBLIC include)
target_link_libraries(sarpd_testing PUBLIC Eigen3::Eigen GTest::gtest)
sarpd_set_warnings(sarpd_testing)

# Every test binary's main(): GoogleTest's, with each test started on a fresh OpenCV random
# generator (src/test_main.cpp).
add_library(sarpd_test_main STATIC src/test_main.cpp)
add_library(sarpd::test_main ALIAS sarpd_test_main)
target_link_libraries(sarpd_test_main PUBLIC GTest::gtest opencv_core)
sarpd_set_warnings(sarpd_test_main)

sarpd_add_test(testing_test SOURCES src/jacobian_check_test.cpp DEPS sarpd::testing)

# A stereo pair of textured planes for the depth tests (camera's and console's).
add_library(sarpd_testing_stereo STATIC src/stereo_scene.cpp)
add_library(sarpd::testing_stereo ALIAS sarpd_testing_stereo)
target_include_directories(sarpd_testing_stereo PUBLIC include)
target_link_libraries(sarpd_testing_stereo PUBLIC sarpd::camera opencv_core opencv_imgproc
                                                  opencv_calib3d)
sarpd_set_warnings(sarpd_testing_stereo)

# study: the peg-transfer user study (paper §III-C,D, §IV): Table I's error kinds and weights.
# It depends on nothing else of sarpd but common, so the simulator's task can report its errors.
sarpd_add_module(study
  SOURCES error_kind.cpp
  PUBLIC_DEPS sarpd::common)

# The study's records and analysis (issue 9): the trials CSV, the statistics (paired t-tests on
# Boost.Math's Student's t), Table III, the box plots of Fig. 7 (PLplot), `sarpd study analyze`'s
# outputs. Libraries only in the private column: the public headers are plain C++.
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
target_sources(sarpd_study PRIVATE trials_csv.cpp statistics.cpp box_plot.cpp analysis.cpp)
target_link_libraries(sarpd_study PRIVATE sarpd::plplot_page Boost::headers PkgConfig::PLPLOT opencv_core
                                          opencv_imgproc opencv_imgcodecs
                                          nlohmann_json::nlohmann_json fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(study_test
    SOURCES error_kind_test.cpp trials_csv_test.cpp statistics_test.cpp box_plot_test.cpp
            analysis_test.cpp
    DEPS sarpd::study opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
endif()

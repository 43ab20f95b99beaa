# viewer: `sarpd view`, the live delayed teleoperation by a person (issue 9). The session (virtual
# masters, the link, the simulated robot with the interactive task, the console, the trials) is
# apart from the window (GLFW input, the ImGui panel), so that it runs and tests headless.
sarpd_add_module(viewer
  SOURCES virtual_master.cpp trial_recorder.cpp viewer_session.cpp
  PUBLIC_DEPS sarpd::console sarpd::sim_pipeline sarpd::sim sarpd::study sarpd::teleop sarpd::geometry
              sarpd::common
  PRIVATE_DEPS fmt::fmt)

# The window: GLFW (already the render module's window system) and Dear ImGui from Debian
# (libimgui-dev: a static library with the GLFW and OpenGL 3 backends; pkg-config "imgui").
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(glfw3 3.3 REQUIRED)
sarpd_add_module(viewer_app
  SOURCES viewer_app.cpp
  PUBLIC_DEPS sarpd::viewer sarpd::render
  PRIVATE_DEPS PkgConfig::IMGUI PkgConfig::EPOXY glfw opencv_imgcodecs opencv_core
               nlohmann_json::nlohmann_json fmt::fmt)
sarpd_gcc_sanitizer_false_positives(viewer_app.cpp)  # std::regex: cmake/Sanitizers.cmake

if(SARPD_BUILD_TESTS)
  sarpd_add_test(viewer_test
    SOURCES virtual_master_test.cpp delay_line_test.cpp trial_recorder_test.cpp
            condition_settings_test.cpp
    DEPS sarpd::viewer sarpd::viewer_app sarpd::study)
  # GL (headless EGL): the whole session, stepped on chosen times.
  sarpd_add_test(viewer_session_test
    SOURCES viewer_session_test.cpp
    DEPS sarpd::viewer sarpd::render)
endif()

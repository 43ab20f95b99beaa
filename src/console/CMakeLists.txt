# console: the product (issue 30): one truth-free Console (the mapping and predictor per arm, the
# checks on arriving frames, the tracker's runner, the overlay rule, the HUD, the renderer)
# configured by a ConsoleConfig that holds only what a real console knows. It never links to the
# simulator: a console that read the simulator's truth would not build.
find_package(Threads REQUIRED)
sarpd_add_module(console
  SOURCES console_config.cpp console_status.cpp arm_teleop.cpp frame_check.cpp tracker_runner.cpp
          overlay_rule.cpp tissue_occlusion.cpp view_warp.cpp camera_view.cpp camera_predictor.cpp
          console.cpp
  PUBLIC_DEPS sarpd::tracking sarpd::render sarpd::teleop sarpd::camera sarpd::kinematics
              sarpd::geometry sarpd::common opencv_core Threads::Threads
  PRIVATE_DEPS fmt::fmt)

if(SARPD_BUILD_TESTS)
  # Without GL: the master side, the frame checks, the overlay rule.
  sarpd_add_test(console_test
    SOURCES arm_teleop_test.cpp frame_check_test.cpp overlay_rule_test.cpp console_config_test.cpp
            tissue_occlusion_test.cpp view_warp_test.cpp camera_view_test.cpp
            camera_predictor_test.cpp
    DEPS sarpd::console sarpd::testing_stereo opencv_core opencv_imgproc)
  # GL (headless EGL): the whole console on synthetic frames.
  sarpd_add_test(console_gl_test SOURCES console_test.cpp
    DEPS sarpd::console sarpd::testing_stereo opencv_core)
  # The tracker's worker thread, a binary of its own so that the tsan preset builds only what it
  # runs. Serial: on the wall clock beside another test it gets too little time under TSan.
  sarpd_add_test(console_realtime_test SOURCES tracker_runner_test.cpp
    DEPS sarpd::console opencv_core PROPERTIES RUN_SERIAL TRUE)
endif()

# sim: the simulated world's pieces: minimum-jerk motion, the scripted peg-transfer operator at the
# master console, and the recorded da Vinci motion as a slave trajectory.
sarpd_add_module(sim
  SOURCES minimum_jerk.cpp peg_transfer_setup.cpp peg_transfer_operator.cpp davinci_recording.cpp
          davinci_replay.cpp peg_transfer_task.cpp
  PUBLIC_DEPS sarpd::teleop sarpd::kinematics sarpd::geometry sarpd::study sarpd::common
  PRIVATE_DEPS sarpd::file_storage opencv_core fmt::fmt)

# The realistic world's effects the console does not model (issue 29): the slave's dynamics, the
# robot's kinematic errors, the endoscope's calibration errors, the images' drawn look, and the
# options that pick them.
target_sources(sarpd_sim PRIVATE arm_dynamics.cpp kinematic_errors.cpp lens_errors.cpp
                                 world_look.cpp world_options.cpp dvrk_instrument.cpp)
target_link_libraries(sarpd_sim PRIVATE sarpd::json_fields nlohmann_json::nlohmann_json)

# The simulated endoscope's images (issue 5): scene state, camera effects, the GL renderer with its
# own shaders (embedded at build time), the procedural tissue texture, and the realistic world's
# camera electronics (issue 29: smoke, auto-exposure, JPEG).
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
include(EmbedShaders)
set(SARPD_SIM_SHADERS shaders/endoscope.vert.glsl shaders/endoscope.frag.glsl)
list(TRANSFORM SARPD_SIM_SHADERS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set(SARPD_SIM_SHADER_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/sim_embedded_shaders.hpp")
sarpd_embed_shaders(OUTPUT "${SARPD_SIM_SHADER_HEADER}" NAMESPACE sarpd::sim::shaders
                    SOURCES ${SARPD_SIM_SHADERS})
target_sources(sarpd_sim PRIVATE scene_state.cpp occlusion.cpp tissue_fold.cpp image_effects.cpp
                                 tissue_texture.cpp
                                 endoscope_renderer.cpp camera_electronics.cpp
                                 "${SARPD_SIM_SHADER_HEADER}")
target_link_libraries(sarpd_sim PUBLIC sarpd::render sarpd::camera opencv_core
                      PRIVATE opencv_imgproc opencv_imgcodecs PkgConfig::EPOXY)
target_include_directories(sarpd_sim PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

if(SARPD_BUILD_TESTS)
  sarpd_add_test(sim_test
    SOURCES minimum_jerk_test.cpp peg_transfer_operator_test.cpp davinci_recording_test.cpp
            peg_transfer_task_test.cpp
    DEPS sarpd::sim sarpd::teleop sarpd::kinematics opencv_core opencv_calib3d fmt::fmt)
  sarpd_add_test(sim_world_test
    SOURCES arm_dynamics_test.cpp kinematic_errors_test.cpp lens_errors_test.cpp
            world_look_test.cpp world_options_test.cpp scene_state_test.cpp
    DEPS sarpd::sim sarpd::kinematics sarpd::camera fmt::fmt)
  # GL tests (headless EGL): the endoscope images and the camera effects.
  sarpd_add_test(sim_image_test
    SOURCES endoscope_renderer_test.cpp image_effects_test.cpp camera_electronics_test.cpp
            occlusion_test.cpp dvrk_instrument_test.cpp
    DEPS sarpd::sim sarpd::render sarpd::camera sarpd::kinematics PkgConfig::EPOXY opencv_core
         opencv_imgproc opencv_imgcodecs opencv_calib3d)
endif()

# The demo's outputs (issue 5): silhouette IoU, per-frame metrics and their summary, metrics.json,
# report.md with PLplot plots, the demo video. Plain data in, files out: a module apart from
# sarpd_sim, so that it builds and tests without the simulator (and without GL).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
sarpd_add_module(sim_report
  SOURCES silhouette.cpp metrics.cpp report.cpp video_writer.cpp
  PUBLIC_DEPS sarpd::teleop sarpd::common opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS sarpd::plplot_page PkgConfig::PLPLOT opencv_imgproc opencv_imgcodecs opencv_videoio
               fmt::fmt spdlog::spdlog)
if(SARPD_BUILD_TESTS)
  sarpd_add_test(sim_report_test
    SOURCES silhouette_test.cpp metrics_test.cpp report_test.cpp video_writer_test.cpp
    DEPS sarpd::sim_report opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
         nlohmann_json::nlohmann_json)
endif()

# The simulator pipeline behind `sarpd demo`, `sarpd sim record` and `sarpd replay` (issue 5):
# its stages (commands, the console of src/console, the robot side: simulated or a dataset, the
# scorer that judges what the console shows), the scenarios, the dataset format, and the two
# drivers, lock-step and real time.
find_package(Threads REQUIRED)
sarpd_add_module(sim_pipeline
  SOURCES world_setup.cpp command_source.cpp scenario.cpp simulated_robot.cpp console_setup.cpp
          run_scorer.cpp world_meter.cpp kinematic_errors_json.cpp world_look_json.cpp
          demo_video.cpp console_bench.cpp
          pipeline.cpp lockstep_pipeline.cpp realtime_pipeline.cpp
          dataset_reader.cpp dataset_writer.cpp dataset_robot.cpp dataset_recorder.cpp
          handeye_capture.cpp
          tracking_evaluation.cpp frame_sequence.cpp zero_delay_drive.cpp
          fault_schedule.cpp fault_metrics.cpp
          pipeline_drivers.cpp ecm_world.cpp robot_side.cpp
  PUBLIC_DEPS sarpd::console sarpd::sim sarpd::sim_report sarpd::render sarpd::teleop
              sarpd::tracking opencv_core
  PRIVATE_DEPS sarpd::camera sarpd::kinematics sarpd::json_fields sarpd::calibration opencv_imgproc opencv_imgcodecs
               nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
if(SARPD_BUILD_TESTS)
  sarpd_add_test(sim_pipeline_test
    SOURCES lockstep_pipeline_test.cpp dataset_test.cpp handeye_capture_test.cpp
            fault_pipeline_test.cpp
    DEPS sarpd::sim_pipeline sarpd::sim_report sarpd::calibration sarpd::camera
         nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs
    # Whole pipelines, minutes under ASan: started first, beside the CLI tests, so that no long
    # one is left at the end with the other core idle (docs/hardening.md, "CI's time").
    PROPERTIES COST 500)
  # The fault schedule's pieces (issue 10), the world meter (issue 29) and the demo video's
  # frames (issue 33), without GL.
  sarpd_add_test(sim_faults_test
    SOURCES fault_schedule_test.cpp fault_metrics_test.cpp display_pacer_test.cpp
            world_meter_test.cpp demo_video_test.cpp
    DEPS sarpd::sim_pipeline sarpd::camera opencv_core nlohmann_json::nlohmann_json)
  # The real-time pipeline's threads, a binary of their own so that the tsan preset builds only
  # what it runs (docs/hardening.md). Serial: on the wall clock, a test run beside another gets
  # too few frames under the sanitizers to check anything.
  sarpd_add_test(sim_realtime_test SOURCES realtime_pipeline_test.cpp
    DEPS sarpd::sim_pipeline sarpd::sim_report opencv_core
    PROPERTIES RUN_SERIAL TRUE)
endif()

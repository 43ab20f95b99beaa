configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.hpp" @ONLY)

# The `sarpd` program. Each module's subcommands live in <module>_commands.cpp.
add_executable(sarpd main.cpp kinematics_commands.cpp camera_commands.cpp render_commands.cpp
                     demo_commands.cpp pipeline_outputs.cpp replay_commands.cpp sim_commands.cpp
                     world_args.cpp track_commands.cpp calibrate_commands.cpp study_commands.cpp
                     view_commands.cpp bench_console_commands.cpp seed_option.cpp
                     predictor_option.cpp)
target_include_directories(sarpd PRIVATE "${CMAKE_CURRENT_BINARY_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sarpd PRIVATE sarpd::viewer_app sarpd::study sarpd::calibration sarpd::json_fields sarpd::sim_pipeline sarpd::tracking sarpd::sim_report sarpd::render sarpd::kinematics sarpd::camera sarpd::geometry sarpd::common
                                    CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
# Where the shipped data (the recorded da Vinci calibration) is, for defaults of the commands.
set_target_properties(sarpd PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd)
sarpd_use_program_allocator(sarpd)
sarpd_tsan_serial_opencv(sarpd)

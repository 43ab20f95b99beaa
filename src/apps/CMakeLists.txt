configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.hpp" @ONLY)
# `sarpd --version` names the commit: a source regenerated at every build, rewritten only when
# the commit changes (the step always runs; Ninja's restat keeps the rest up to date).
set(SARPD_GIT_COMMIT_CPP "${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp")
add_custom_target(sarpd_git_commit
                  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUTPUT=${SARPD_GIT_COMMIT_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
                  BYPRODUCTS "${SARPD_GIT_COMMIT_CPP}"
                  COMMENT "Reading the git commit for sarpd --version" VERBATIM)

# The `sarpd` program. Each module's subcommands live in <module>_commands.cpp.
add_executable(sarpd main.cpp kinematics_commands.cpp camera_commands.cpp render_commands.cpp
                     demo_commands.cpp pipeline_outputs.cpp replay_commands.cpp sim_commands.cpp
                     world_args.cpp track_commands.cpp calibrate_commands.cpp study_commands.cpp
                     view_commands.cpp bench_console_commands.cpp seed_option.cpp
                     predictor_option.cpp "${SARPD_GIT_COMMIT_CPP}")
add_dependencies(sarpd sarpd_git_commit)
target_include_directories(sarpd PRIVATE "${CMAKE_CURRENT_BINARY_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sarpd PRIVATE sarpd::viewer_app sarpd::study sarpd::calibration sarpd::json_fields sarpd::sim_pipeline sarpd::tracking sarpd::sim_report sarpd::render sarpd::kinematics sarpd::camera sarpd::geometry sarpd::common
                                    CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
# Where the shipped data (the recorded da Vinci calibration) is, for defaults of the commands.
set_target_properties(sarpd PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
sarpd_set_warnings(sarpd)
sarpd_use_program_allocator(sarpd)
sarpd_tsan_serial_opencv(sarpd)

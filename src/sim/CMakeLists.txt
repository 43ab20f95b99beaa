# sim: the simulated world's pieces: minimum-jerk motion, the scripted peg-transfer operator at the
# master console, and the recorded da Vinci motion as a slave trajectory.
sarpd_add_module(sim
  SOURCES minimum_jerk.cpp peg_transfer_setup.cpp peg_transfer_operator.cpp davinci_recording.cpp
          davinci_replay.cpp
  PUBLIC_DEPS sarpd::teleop sarpd::kinematics sarpd::geometry sarpd::common
  PRIVATE_DEPS sarpd::file_storage opencv_core fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(sim_test
    SOURCES minimum_jerk_test.cpp peg_transfer_operator_test.cpp davinci_recording_test.cpp
    DEPS sarpd::sim sarpd::teleop sarpd::kinematics opencv_core opencv_calib3d fmt::fmt)
endif()
